"""Carry a committed picture over a NUMERICS_VERSION bump that did not touch what it shows.

    python scripts/restamp.py --from 4 --reason "no run of it has the label-stability stop" \
        docs/figures/sup_osc.png ...

A bump of ``pglsolver.NUMERICS_VERSION`` makes tests/docs fail on every picture stamped with the
old version (:func:`pglsolver.figures.style.provenance`). A picture drawn from no solve the bump
changes — a theory figure, or runs without the part of the numerics that changed — is the same
picture under the new version; this rewrites its ``numerics_version`` to this code's and records
the old one and the reason in a ``restamped`` text chunk, pixels untouched. It refuses a picture
of a study (``study`` other than "none": redraw it from a fresh run, scripts/docs_pictures.py)
and one not stamped with ``--from``. Whether the reason holds is the caller's to check: say it
in the commit.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from PIL import Image, PngImagePlugin

from pglsolver import NUMERICS_VERSION
from pglsolver.io import atomic_path


def restamp(png: Path, old: str, reason: str) -> None:
    """Rewrite ``png``'s numerics_version from ``old`` to this code's (ValueError if it is not
    a picture of no study stamped with ``old``)."""
    img = Image.open(png)
    meta = {k: v for k, v in img.info.items() if isinstance(v, str)}
    if meta.get("study") != "none":
        raise ValueError(
            f"{png}: study={meta.get('study')!r}: redraw a study's picture from its run"
        )
    if meta.get("numerics_version") != old:
        raise ValueError(f"{png}: numerics_version={meta.get('numerics_version')!r}, not {old!r}")
    meta["numerics_version"] = NUMERICS_VERSION
    meta["restamped"] = f"numerics_version {old} -> {NUMERICS_VERSION}: {reason}"
    info = PngImagePlugin.PngInfo()
    for k, v in meta.items():
        info.add_text(k, v)
    img.load()
    with atomic_path(png) as tmp:
        img.save(tmp, format="PNG", pnginfo=info)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("pictures", nargs="+", type=Path)
    ap.add_argument("--from", dest="old", required=True, help="the version they carry now")
    ap.add_argument("--reason", required=True, help="why the bump does not change them")
    a = ap.parse_args(argv)
    try:
        for png in a.pictures:
            restamp(png, a.old, a.reason)
            print(f"{png}: numerics_version {a.old} -> {NUMERICS_VERSION}")
    except ValueError as e:
        print(f"restamp: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
