"""The paper's claims that no figure of docs/paper.md draws, computed into docs/paper/claims.json
(pglsolver.paper.claims), then the page rendered again with them.

    python scripts/paper_claims.py [density] [she] [mesh]   # all three when none is named
    python scripts/paper_claims.py figure                   # docs/paper/claims.png only

density: Fig. interf_fig's run with the density coupling at K = 0, 0.25, 0.5, 0.75 (4 runs,
about 13 minutes on one core);
she: the Swift-Hohenberg equation's spots (sh1) at 7 delta from 2 radii (about a minute);
mesh: every sequence of config/paper.yaml again at 256² (about 12 minutes of solves). The runs
are kept in results/paper_claims/. Each part replaces its own entry of claims.json, keeping
the others; then docs/paper/claims.png is drawn from the density and SHE runs (where both are
there) and the page (docs/paper.md) is rendered again from every JSON of docs/paper.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from pglsolver.paper import claims, draw
from pglsolver.paper.layout import PaperLayout
from pglsolver.paper.numbers import paper_settings, read_notes, write_numbers
from pglsolver.paper.page import load_numbers, write_page
from pglsolver.study.config import load_config

CONFIG = "config/paper.yaml"
WORK = Path("results/paper_claims")


def main(parts: list[str]) -> int:
    paper = paper_settings(load_config(CONFIG))
    out = Path(paper["out"])
    layout = PaperLayout(out=out)
    path = layout.claims
    data = json.loads(path.read_text()) if path.exists() else {}
    seqs = paper["sequences"]
    WORK.mkdir(parents=True, exist_ok=True)
    for part in parts or ["density", "she", "mesh"]:
        t0 = time.perf_counter()
        if part == "figure":
            continue
        if part == "density":
            data["density"] = claims.density_interface(seqs["interf_fig"], work=WORK)
        elif part == "she":
            data["she"] = claims.she_spots(work=WORK)
        elif part == "mesh":
            coarse = {name: json.loads((out / f"{name}.json").read_text()) for name in seqs}
            data["mesh"] = claims.mesh_check(seqs, coarse, WORK, progress=print)
        else:
            print(f"unknown part {part!r}: density, she or mesh", file=sys.stderr)
            return 2
        print(f"{part}: {time.perf_counter() - t0:.0f} s")
        write_numbers(data, path)
    if "density" in data and "she" in data:
        picture = layout.picture("claims")
        draw.claims(data, WORK, picture, dpi=paper["dpi"], meta=draw.figure_meta())
        data["picture"] = picture.name
        write_numbers(data, path)
    write_page(out, paper["page"], read_notes(paper["notes"]))
    print(f"wrote {path} and {paper['page']} ({len(load_numbers(out))} figures)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
