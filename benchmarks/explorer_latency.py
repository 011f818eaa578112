"""Latency of one CubeExplorer control change with the Agg backend: recompute, then redraw.

Run: .venv/bin/python benchmarks/explorer_latency.py   (prints medians in ms as JSON)
"""
import json
import sys
import time

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from pilsencube.widgets import CubeExplorer  # noqa: E402


def measure(changes=40, **values):
    explorer = CubeExplorer(**values)
    explorer._show = lambda: explorer.figure.canvas.draw()  # what a redraw costs, without a notebook
    compute, total = [], []
    for i in range(changes):
        start = time.perf_counter()
        explorer.controls["yaw_deg"].value = float(-170 + 8.5 * i)  # triggers compute() and draw()
        total.append(time.perf_counter() - start)
        start = time.perf_counter()
        explorer.compute()
        compute.append(time.perf_counter() - start)
    return {"median_change_ms": 1e3 * float(np.median(total)), "median_compute_ms": 1e3 * float(np.median(compute))}


def main():
    result = {f"{model}/{method}": measure(model=model, method=method)
              for model in ("physical", "thesis") for method in ("vector", "thesis")}
    json.dump(result, sys.stdout, indent=1)
    print()
    return result


if __name__ == "__main__":
    main()
