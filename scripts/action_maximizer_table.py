#!/usr/bin/env python3
"""Markdown tables (one per problem) from action_maximizer_benchmark JSON output: evaluations,
value gap to the reference maximum, and median CPU time per decision with its ratio to grid-40
(measured side by side in the same run)."""
import json
import sys
from collections import OrderedDict

data = json.load(open(sys.argv[1]))
rows = OrderedDict()
for b in data["benchmarks"]:
    if b.get("aggregate_name") != "median":  # run with --benchmark_repetitions
        continue
    _, problem, method = b["run_name"].split("/", 2)
    rows.setdefault(problem, []).append((method, b))
for problem, entries in rows.items():
    base = next(b["cpu_time"] for m, b in entries if m == "grid-40")
    print(f"\n**{problem}**\n")
    print("| method | evaluations | gap to max | CPU time per decision [us] | time / grid-40 |")
    print("|---|---:|---:|---:|---:|")
    for method, b in entries:
        us = b["cpu_time"] / 1000.0 if b["time_unit"] == "ns" else b["cpu_time"]
        print(f"| `{method}` | {b['evals']:.0f} | {b['gap']:.2g} | {us:.1f} | {b['cpu_time'] / base:.1f} |")
