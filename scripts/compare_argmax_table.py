#!/usr/bin/env python3
"""Markdown table of `vfa compare-argmax` results (OUT/results.json), as in docs/action_selection.md.

Usage: scripts/compare_argmax_table.py OUT/results.json
"""
import json
import sys


def main(path):
    r = json.load(open(path))
    counts = ", ".join(f"{k} {v}" for k, v in r["states_by_source"].items())
    print(f"{r['states']} decision states ({counts}); {r['model']}; reference: best of "
          f"{r['reference']} and every maximiser, mean {r['mean_reference_value']:.6f}\n")
    print("| maximiser | mean V | mean shortfall | max shortfall | within "
          f"{r['tolerance']:g} | evaluations | us / decision |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for m in r["maximizers"]:
        if "skipped" in m:
            print(f"| `{m['maximizer']}` | skipped: no exact gradient | | | | | |")
            continue
        print(f"| `{m['maximizer']}` | {m['mean_value']:.6f} | {m['mean_shortfall']:.2g} | "
              f"{m['max_shortfall']:.2g} | {m['share_within_tolerance']:.3f} | "
              f"{m['mean_evaluations']:.1f} | {m['mean_microseconds']:.0f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
