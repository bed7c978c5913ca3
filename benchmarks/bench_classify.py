"""Speed of the classifier: median wall time per N = 256 field (one core).

OMP_NUM_THREADS=1 python benchmarks/bench_classify.py [--repeat 15]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

from pglsolver.analysis.classify import classify
from pglsolver.analysis.patterns import class_names
from pglsolver.analysis.synthetic import Transform, synthetic


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=15)
    p.add_argument("-n", type=int, default=256)
    a = p.parse_args()
    fields = [synthetic(k, Transform(n=a.n, noise=0.05), seed=1) for k in class_names()]
    times = []
    for _ in range(a.repeat):
        for psi, box in fields:
            t0 = time.perf_counter()
            classify(psi, box)
            times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    n_calls, n_fields, fastest = len(times), len(fields), 1e3 * min(times)
    print(f"classify: median {1e3 * med:.1f} ms per N={a.n} field "
          f"({n_calls} calls over {n_fields} patterns; min {fastest:.1f} ms)")  # fmt: skip


if __name__ == "__main__":
    main()
