"""The paper's figures regenerated: each declared once (``registry``: caption, parameters,
pictures and its compute, draw and render steps), its files laid out by ``layout``, made by the
jobs of ``jobs`` (workflow/rules/paper.smk) and shown against the paper on ``page``
(docs/paper.md). The numbers (``theory``, ``numbers``), tables and page import no figure
module; ``draw`` calls :mod:`pglsolver.figures` when a figure is drawn."""
