"""Carry a committed picture over a NUMERICS_VERSION bump that did not touch what it shows.

    python scripts/restamp.py --from 4 --reason "no run of it has the label-stability stop" \
        docs/figures/sup_osc.png ...
    python scripts/restamp.py --from 4 --label-stop-only --reason "..." docs/figures/drift_*.png

A bump of ``pglsolver.NUMERICS_VERSION`` makes tests/docs fail on every picture stamped with the
old version (:func:`pglsolver.figures.style.provenance`). A picture drawn from no solve the bump
changes — a theory figure, or runs without the part of the numerics that changed — is the same
picture under the new version; this rewrites its ``numerics_version`` to this code's and records
the old one and the reason in a ``restamped`` text chunk, pixels untouched. It refuses a picture
of a study (``study`` other than "none": redraw it from a fresh run, scripts/docs_pictures.py)
and one not stamped with ``--from``. With ``--label-stop-only`` (a bump that changed only the
label-stability stop) it also takes a study's picture whose shipped config
(config/<study>.yaml) runs without that stop (``convergence.enabled`` false) and still has the
picture's config hash. Whether the reason holds is the caller's to check: say it in the
commit.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from PIL import Image, PngImagePlugin

from pglsolver import NUMERICS_VERSION
from pglsolver.io import atomic_path

ROOT = Path(__file__).resolve().parents[1]


def _without_label_stop(meta: dict[str, str]) -> bool:
    """Whether a study's picture is of its shipped config, and that config has no label stop."""
    from pglsolver.figures.style import config_hash
    from pglsolver.study.config import load_config

    study = meta.get("study", "")
    path = ROOT / "config" / ("config.yaml" if study == "default" else f"{study}.yaml")
    if not path.is_file():
        return False
    cfg = load_config(str(path))
    return not cfg["convergence"]["enabled"] and meta.get("config_hash") == config_hash(cfg)


def restamp(png: Path, old: str, reason: str, label_stop_only: bool = False) -> None:
    """Rewrite ``png``'s numerics_version from ``old`` to this code's (ValueError if it is not
    a picture of no study stamped with ``old``, or with ``label_stop_only`` one of a study
    without the label-stability stop)."""
    img = Image.open(png)
    meta = {k: v for k, v in img.info.items() if isinstance(v, str)}
    if meta.get("study") != "none" and not (label_stop_only and _without_label_stop(meta)):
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
    ap.add_argument("--label-stop-only", action="store_true",
                    help="the bump changed only the label-stability stop: also take pictures of "
                         "studies whose shipped config runs without it")  # fmt: skip
    a = ap.parse_args(argv)
    try:
        for png in a.pictures:
            restamp(png, a.old, a.reason, a.label_stop_only)
            print(f"{png}: numerics_version {a.old} -> {NUMERICS_VERSION}")
    except ValueError as e:
        print(f"restamp: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
