#!/usr/bin/env bash
# Regenerates docs/RESULTS.md from scratch: installs what is missing, builds vfa (Release), runs
# every experiment, comparison and sweep the report cites into runs/results[-quick]/, then writes
# docs/RESULTS.md from their results (scripts/results_report.py). The report states the command,
# the machine and how long it took.
#   scripts/results.sh           # the full report: 500 autoland runs, 2 x 3000 path-planning
#                                # trials, 200 runs per sweep row; 3 seeds per row of the sweeps
#                                # over the paper's fitted network and Q-learning, 1 seed per row
#                                # of the sweeps that train the default pipeline (see below);
#                                # measured: 88 min 30 s after the build on 2 shared cores,
#                                # before session 9 added the five training seeds (about 25 min
#                                # more: five trainings and 5 x 500 evaluation runs)
#   scripts/results.sh --quick   # the same tables, small budgets (measured: 8 min 15 s after
#                                # the build, with the CI beside it), written to
#                                # runs/results-quick/RESULTS.md instead of docs/RESULTS.md
#   scripts/results.sh --resume  # continues an interrupted run in the same checkout: finished
#                                # steps are kept (each leaves OUT/steps/NAME with its seconds),
#                                # an interrupted sweep continues (vfa ablate --resume), any other
#                                # interrupted step runs again. It refuses when the code differs
#                                # from the commit the run started at (OUT/commit), so every
#                                # number in the report comes from one commit.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0 resume=0
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --resume) resume=1 ;;
    *) echo "usage: scripts/results.sh [--quick] [--resume]" >&2; exit 2 ;;
  esac
  shift
done
scripts/install_deps.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DVFA_BUILD_TESTS=ON -DVFA_BUILD_BENCHMARKS=ON > /dev/null
cmake --build build -j"$jobs" --target vfa_cli dynamics_benchmark euler_vs_cvode_test
vfa=build/bin/vfa
if [ $quick = 1 ]; then
  out=runs/results-quick; report=$out/RESULTS.md
  runs=40; trials=200; seeds=1; method_seeds=1; sweep_runs=20; ref_runs=200
  # The default pipeline with small budgets: P+ / P- trained for 100 epochs instead of 800,
  # 300 backward trajectories instead of 4000 (about 5500 patterns; the value iteration's cost
  # grows with their square), smaller combined rounds where the exploration sweep turns them on.
  # The quick budgets check that every step runs; they do not reproduce the figures: with
  # 1200 (or 600) trajectories and the learned P+ the default pipeline already lands 0 of 40
  # (session 4), it needs thousands (4000 by default since session 7, docs/autoland.md).
  budget=(--set trajectories=300 --set projections.epochs=100 --set combined_rounds=1
          --set combined_episodes=50)
  fitters=(--set rprop_epochs=100 --set ceres_iterations=5 --set max_seconds=5
           --set fitters=rprop+,irprop+,rprop-lm,ceres-lm:cgnr)
  # The small backward exploration gives fewer patterns than the default 10000 (1326 with
  # seed 1 in session 23).
  pattern_points=(--set train_points=800 --set test_points=400)
  argmax_budget=(--set pattern_states=20 --set episode_states=10 --set start_states=10 --set repeats=1)
  qbins=4,6; qepisodes=(--set qlearning.episodes=20000)
else
  out=runs/results; report=docs/RESULTS.md
  # A row of a sweep over the default pipeline trains it anew (about 5 CPU minutes: backward
  # exploration and 12 sweeps of value iteration over about 54000 patterns), so those sweeps run
  # one training seed per row; three would take the script from about 1.5 to about 4 hours on
  # 2 cores. The sweeps over the paper's fitted network train in seconds and run three.
  runs=500; trials=3000; seeds=3; method_seeds=1; sweep_runs=200; ref_runs=1000
  budget=(); fitters=(); pattern_points=(); argmax_budget=(); qbins=6,10; qepisodes=()
fi
# The paper's fitted network (backward exploration, 300 trained neurons), for the ablations
# that concern the fit itself (shape, structure adaptation, trainer, neuron count).
fitted=(--set exploration=backward --set epochs=100 --set neurons=300 --set sigma=0.08
        --set max_patterns=5000 --set max_neurons=800)
# The code the numbers come from: everything that is built or run.
code=(CMakeLists.txt cmake libvfa dynamics solvers experiments benchmarks tests scripts)
if [ $resume = 1 ]; then
  if [ ! -f "$out/commit" ]; then
    echo "results.sh --resume: $out/commit is missing; nothing to resume (run without --resume)" >&2
    exit 2
  fi
  if ! git diff --quiet "$(cat "$out/commit")" -- "${code[@]}"; then
    echo "results.sh --resume: the code differs from commit $(cat "$out/commit"), where the run" \
         "in $out started; start again without --resume" >&2
    exit 2
  fi
else
  if ! git diff --quiet HEAD -- "${code[@]}"; then
    echo "results.sh: uncommitted changes to the code; commit them first, so that the report" \
         "names the commit its numbers come from" >&2
    exit 2
  fi
  rm -rf "$out"
  mkdir -p "$out/steps"
  git rev-parse HEAD > "$out/commit"
fi
begin=$(date +%s)
# step NAME TITLE COMMAND...: runs COMMAND unless an earlier run of this checkout finished it.
# Its seconds go to $out/steps/NAME, so the report's time is the sum of the steps' own times,
# however many sessions the run took. An interrupted step leaves its seconds so far in
# $out/steps/NAME.partial, and its next run adds them, since a resumed sweep keeps its rows.
step() {
  local name=$1 title=$2; shift 2
  if [ -f "$out/steps/$name" ]; then
    echo "== $title: kept from an earlier run ($(cat "$out/steps/$name") s)" >&2
    return
  fi
  echo "== $title ($(( $(date +%s) - begin )) s)" >&2
  local before=0 t0
  if [ -f "$out/steps/$name.partial" ]; then before=$(cat "$out/steps/$name.partial"); fi
  t0=$(date +%s)
  trap 'echo $(( before + $(date +%s) - t0 )) > "$out/steps/$name.partial"; exit 130' INT TERM
  "$@"
  trap - INT TERM
  echo $(( before + $(date +%s) - t0 )) > "$out/steps/$name"
  rm -f "$out/steps/$name.partial"
}
ablate_resume=()
if [ $resume = 1 ]; then ablate_resume=(--resume); fi

headline() {
  rm -rf "$out/autoland"
  "$vfa" autoland --runs "$runs" "${budget[@]}" --out "$out/autoland"
}
step autoland "autoland, the paper's headline (section 4.2)" headline
P=(--set "projection_dir=$out/autoland/projections")  # the sweeps reuse its trained P+ / P-
step pathplan "path planning (section 4.1)" \
  "$vfa" pathplan --trials "$trials" --out "$out/pathplan"
compare_fitters() {
  "$vfa" compare-fitters "${fitters[@]}" --out "$out/compare-fitters"
  "$vfa" compare-fitters "${fitters[@]}" "${pattern_points[@]}" --set problem=patterns \
    --set "patterns_file=$out/autoland/patterns.csv" --out "$out/compare-fitters-autoland"
}
step compare-fitters \
  "fitter comparison: the issue's smooth 5-D target, and autoland value-function patterns" \
  compare_fitters
step compare-argmax "argmax comparison on the aircraft with the trained value function" \
  "$vfa" compare-argmax --load "$out/autoland" "${argmax_budget[@]}" --out "$out/compare-argmax"
euler_vs_cvode() {
  "$vfa" simulate aircraft --integrator euler --runs "$ref_runs" --out "$out/reference-euler"
  "$vfa" simulate aircraft --integrator cvode --runs "$ref_runs" --out "$out/reference-cvode"
  # The per-step cost ratio (Google Benchmark, both integrators side by side in one run) and the
  # one-step and open-loop trajectory differences (the test's "[ finding ]" lines).
  build/bin/dynamics_benchmark --benchmark_filter='BM_AircraftDynamics_' \
    --benchmark_out="$out/dynamics_benchmark.json" --benchmark_out_format=json > /dev/null
  build/bin/euler_vs_cvode_test > "$out/euler_vs_cvode.txt" ||
    echo "euler_vs_cvode_test failed (its findings are still in $out/euler_vs_cvode.txt)" >&2
}
step euler-vs-cvode "Euler vs CVODE: the reference controller on both, and the step costs" \
  euler_vs_cvode
sweep() {  # name, seeds, then the grid (and any fixed --set) arguments
  local name=$1 n=$2; shift 2
  step "abl-$name" "sweep $name" "$vfa" ablate autoland "$@" "${P[@]}" --seeds "$n" \
    --runs "$sweep_runs" --out "$out/abl-$name" "${ablate_resume[@]}"
}
# The method as it runs by default, over five training seeds, each evaluated like the headline.
step abl-training-seeds "sweep training-seeds" \
  "$vfa" ablate autoland --set baselines=false "${budget[@]}" "${P[@]}" --seeds 5 \
  --runs "$runs" --out "$out/abl-training-seeds" "${ablate_resume[@]}"
# Pairs of projections trained anew (so no projection_dir): pair 1 is the headline's own.
step abl-projection-seeds "sweep projection-seeds" \
  "$vfa" ablate autoland --grid projections.seed=2,3,4 --set baselines=false "${budget[@]}" \
  --seeds "$method_seeds" --runs "$sweep_runs" --out "$out/abl-projection-seeds" \
  "${ablate_resume[@]}"
sweep integrator "$method_seeds" --grid integrator=euler,cvode "${budget[@]}"
sweep projection "$method_seeds" --grid projection=learned,true "${budget[@]}"
sweep exploration "$method_seeds" --grid exploration=backward,forward,combined,bidirectional "${budget[@]}"
sweep argmax "$method_seeds" --grid 'argmax=grid-40,grid+previous-40,random-40,nlopt:LN_BOBYQA' "${budget[@]}"
sweep gamma "$method_seeds" --grid gamma=0.98,0.985,0.99 "${budget[@]}"
sweep value-iteration "$method_seeds" --grid value_iteration=0,3,6,12 "${budget[@]}"
sweep value-function "$method_seeds" --grid epochs=0,100 --set neurons=300 --set sigma=0.08 --set max_patterns=5000 "${budget[@]}"
# The fitted network of the paper.
sweep shape "$seeds" --grid shape=isotropic,diagonal "${fitted[@]}"
sweep structure "$seeds" --grid merge=true,false --grid prune=true,false --grid insert=true,false "${fitted[@]}"
sweep neurons "$seeds" --grid neurons=100,300,600 "${fitted[@]}"
sweep fitter "$seeds" --grid fitter=irprop+,rprop+,lm "${fitted[@]}"
sweep qlearning "$seeds" --grid method=q-learning --grid "qlearning.bins=$qbins" "${qepisodes[@]}"
elapsed=$(cat "$out"/steps/* | awk '{s += $1} END {print s}')  # every step finished: no partials
echo "== writing $report" >&2
command="scripts/results.sh$([ $quick = 1 ] && echo ' --quick')"
python3 scripts/results_report.py "$out" "$report" "$command" "$elapsed"
echo "wrote $report (${elapsed} s of steps)"
