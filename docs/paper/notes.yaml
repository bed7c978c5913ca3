# What each picture of docs/paper.md shows (read by the rule paper_page), written after looking at it.
{}
