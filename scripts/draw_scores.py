#!/usr/bin/env python3
"""Scores each training draw's judging flights three ways (Python standard library only).

usage: draw_scores.py RUN_DIR...

RUN_DIR is the --out of a `vfa autoland` run with draws > 1 (draw_combine=best), which writes
draw k's judging flights to draw_flights<k>.csv. Per draw, prints
  L  the landings (draw_score=landings, the default judge),
  M  the landings that touch down inside table 1's target region shrunk by 10% of its extent on
     each side of d_x, alpha, V_x and V_h (draw_score=margin, draw_margin=0.1),
  S  the sum over landings of the normalised margin min over those four of
     min(x - lo, hi - x) / (hi - lo) (not a key of vfa; docs/autoland_sessions.md, session 17),
and, for each score, the draw it keeps among the first two and among the first three draws (ties
keep the earlier draw, as SelectDraw does). One JSON line per RUN_DIR.
"""
import csv
import glob
import json
import os
import re
import sys

# Table 1's target region at touchdown, paper units (dynamics/src/autoland.cc).
TARGET = {"d_x_km": (0.0, 3.0), "alpha_deg": (0.0, 30.0), "v_x_kmh": (0.0, 300.0),
          "v_h_kmh": (-25.0, 0.0)}
LANDED = 1  # episodes.csv's outcome code


def scores(path):
    landed = with_margin = 0
    soft = 0.0
    with open(path) as f:
        for row in csv.DictReader(f):
            if int(float(row["outcome"])) != LANDED:
                continue
            landed += 1
            margin = min(min(float(row["final_" + d]) - lo, hi - float(row["final_" + d])) / (hi - lo)
                         for d, (lo, hi) in TARGET.items())
            with_margin += 1 if margin >= 0.1 else 0
            soft += max(margin, 0.0)
    return landed, with_margin, soft


def keep(values):
    best = 0
    for k, v in enumerate(values):
        if v > values[best]:
            best = k
    return best


def main(dirs):
    if not dirs:
        sys.exit(__doc__)
    for d in dirs:
        numbered = [(re.search(r"draw_flights(\d+)\.csv$", p), p)
                    for p in glob.glob(os.path.join(d, "draw_flights*.csv"))]
        files = [p for _, p in sorted((int(m.group(1)), p) for m, p in numbered if m)]
        if not files:
            sys.exit(f"draw_scores.py: no draw_flights<k>.csv in {d}")
        try:
            per_draw = [scores(f) for f in files]
        except (KeyError, ValueError) as e:  # a missing column or a field that is not a number
            sys.exit(f"draw_scores.py: {d}: not a draw_flights<k>.csv of vfa autoland ({e!r})")
        out = {"dir": os.path.basename(os.path.normpath(d))}
        for name, i in (("L", 0), ("M", 1), ("S", 2)):
            values = [s[i] for s in per_draw]
            out[name] = [round(v, 2) for v in values]
            for n in (2, 3):
                if len(values) >= n:
                    out[f"keep_{name}_of_{n}"] = keep(values[:n])
        print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1:])
