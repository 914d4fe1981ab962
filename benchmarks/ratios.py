#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Reads Google Benchmark JSON (--benchmark_format=json or --benchmark_out) and prints a
Markdown table of every <stage>/<impl>/<size> benchmark with its time and the ratio of the
reference implementation (opencv, pcl, flann-*, or reid-bruteforce for matching) to ours.

  benchmarks/ratios.py bench_extract.json bench_matching.json

With --configs, the JSON of the benchmark matrix (examples/bench_configs) instead becomes one table of
configurations sorted by any column, with a Pareto plot (configs_table.py beside this script):

  benchmarks/ratios.py --configs matrix.json --sort rank1 --pareto pareto.png
"""
import json
import os
import sys
from collections import defaultdict

REFERENCES = ("opencv", "pcl", "flann")


def load(paths):
    rows = []
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        for b in data["benchmarks"]:
            if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
                continue
            name = b.get("run_name", b["name"]).replace("/real_time", "")
            rows.append((name, b["real_time"], b["cpu_time"], b["time_unit"]))
    return rows


def to_ms(t, unit):
    return t * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[unit]


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--configs":
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import configs_table
        return configs_table.main(sys.argv[2:])
    rows = load(sys.argv[1:])
    groups = defaultdict(dict)  # (stage, size) -> impl -> ms
    order = []
    for name, real, _cpu, unit in rows:
        parts = name.split("/")
        if len(parts) < 3:
            continue
        stage, impl, size = parts[0], parts[1], "/".join(parts[2:])
        key = (stage, size)
        if key not in groups:
            order.append(key)
        groups[key][impl] = to_ms(real, unit)
    print("| stage | size | implementation | time (ms) | reference / this |")
    print("|---|---|---|---|---|")
    for key in order:
        impls = groups[key]
        ref = next((impls[i] for i in impls if i.startswith(REFERENCES)), None)
        if ref is None:
            ref = impls.get("reid-bruteforce")
        for impl, ms in impls.items():
            ratio = f"{ref / ms:.1f}x" if ref and not impl.startswith(REFERENCES) and impl != "reid-bruteforce" else ""
            if impl.startswith("flann") and "reid-bruteforce" in impls:
                ratio = f"{impls['reid-bruteforce'] / ms:.1f}x vs brute force"
            print(f"| {key[0]} | {key[1]} | {impl} | {ms:.4f} | {ratio} |")


if __name__ == "__main__":
    main()
