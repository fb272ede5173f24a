#!/bin/bash
# End-to-end checks of `vfa ablate` on the demo (fast): a tiny grid writes the table; --resume
# runs only what is missing; two shards merged give the unsharded table (timing columns aside).
set -euo pipefail
vfa="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
common=(demo --grid shape=isotropic,diagonal --seeds 2 --set rounds=1 --set epochs_per_round=30
        --set train_points=200 --set test_points=200 --set neurons=15 --jobs 2)
# Drops the timing column (training s) so tables of separate sweeps can be compared.
strip() { cut -d, -f1-9,11- "$1"; }

"$vfa" ablate "${common[@]}" --out "$work/full" > "$work/full.txt"
grep -q "4 of 4 runs finished" "$work/full.txt"
test -f "$work/full/ablation.md" && test -f "$work/full/ablation.csv"

# Reusing a sweep directory without --resume is refused, and loses nothing.
if "$vfa" ablate "${common[@]}" --out "$work/full" 2> "$work/refused.txt"; then exit 1; fi
grep -q "already holds a sweep" "$work/refused.txt"
test -f "$work/full/runs/c000-s1/results.json"

# Resume after losing one run: only that one runs again.
rm "$work/full/runs/c001-s2/results.json"
"$vfa" ablate "${common[@]}" --out "$work/full" --resume > "$work/resume.txt" 2> "$work/resume.err"
grep -q "4 runs in this shard, 3 finished, 1 to run" "$work/resume.err"
grep -q "4 of 4 runs finished" "$work/resume.txt"

# Two shards, merged, equal the unsharded sweep.
"$vfa" ablate "${common[@]}" --shard 0/2 --out "$work/s0" > /dev/null
"$vfa" ablate "${common[@]}" --shard 1/2 --out "$work/s1" > /dev/null
"$vfa" ablate --merge "$work/s0" "$work/s1" --out "$work/merged" > /dev/null
diff <(strip "$work/full/ablation.csv") <(strip "$work/merged/ablation.csv")
echo "ablate CLI checks passed"
