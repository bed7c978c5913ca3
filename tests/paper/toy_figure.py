"""A toy paper figure, declared outside the package: the squares of 0..n-1 and their sum.

Its declaration (:data:`TOY`) and its compute, draw and render steps are all it takes; the test
(test_toy_figure.py) registers it and makes it through the paper's workflow.
"""

from __future__ import annotations

from pglsolver.paper.figure import Computed, PaperFigure


def compute(params, inputs):
    """The table x, x² for x = 0..n-1."""
    rows = [{"x": x, "x2": x * x} for x in range(params["n"])]
    return Computed({"params": params, "rows": rows, "sum": sum(r["x2"] for r in rows)})


def draw(computed, pictures, *, dpi, meta):
    """x² against x, one picture."""
    import matplotlib.pyplot as plt

    from pglsolver.figures.style import save

    fig, ax = plt.subplots(figsize=(2.0, 1.5))
    rows = computed.numbers["rows"]
    ax.plot([r["x"] for r in rows], [r["x2"] for r in rows], "ko-")
    save(fig, pictures[0], dpi, meta)


def render(numbers):
    """One row: the sum of the squares."""
    n = numbers["params"]["n"]
    return [("sum of x² for x < n", f"n(n−1)(2n−1)/6 at n = {n}", f"{numbers['sum']}")], ""


TOY = PaperFigure("toy", "A toy: the squares of 0..n-1.", ("toy",), compute, draw, render,
                  params={"n": 5})  # fmt: skip
