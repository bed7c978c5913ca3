"""The kill round's bookkeeping (benchmarks/kill_round.py): which files count as finished."""

import base64
import os

from kill_round import RUNS, file_id, finished_files, incomplete_outputs


def _mark(work, path: str, max_len: int = 255) -> None:
    """Snakemake's incomplete marker of ``path`` (urlsafe base64, split into @-folders)."""
    b64 = base64.urlsafe_b64encode(path.encode()).decode()
    parts = [b64[i : i + max_len - 1] for i in range(0, len(b64), max_len - 1)]
    marker = work.joinpath(".snakemake", "incomplete", *["@" + p for p in parts[:-1]], parts[-1])
    marker.parent.mkdir(parents=True, exist_ok=True)
    marker.write_text("{}")


def test_incomplete_outputs_are_not_finished(tmp_path):
    """A state or label file Snakemake marked incomplete (a job running at the kill; a long
    path's marker split into folders) is not finished; the others are, with their id."""
    d = tmp_path / RUNS / "omega~0.5" / "/".join(["x" * 50] * 5) / "seed~1"  # a long path
    d.mkdir(parents=True)
    for name in ("state.nc", "label.nc", ".solved.abc.nc"):
        (d / name).write_bytes(name.encode())
    label = d.relative_to(tmp_path) / "label.nc"
    _mark(tmp_path, str(label))
    assert incomplete_outputs(tmp_path) == {(tmp_path / label).resolve()}
    done = finished_files(tmp_path)
    assert list(done) == [str(d.relative_to(tmp_path) / "state.nc")]
    state = d / "state.nc"
    before = done[str(state.relative_to(tmp_path))]
    os.utime(state, ns=(before[1] + 10, before[1] + 10))  # touched: mtime differs
    assert file_id(state) != before
