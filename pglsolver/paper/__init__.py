"""The paper's figures regenerated: their parameters, runs and numbers (``numbers``) and the
page that shows them against the paper (``page``, docs/paper.md)."""
