#!/usr/bin/env bash
# The main job: install what is missing, build vfa (Release) and run the default experiment, the
# paper's aircraft autoland (section 4.2) end to end: 500 evaluation runs, about 8 minutes on 2
# cores after the build. Extra arguments go to the experiment, e.g.
# scripts/run.sh --seed 2 --out runs/autoland_s2
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DVFA_BUILD_TESTS=OFF -DVFA_BUILD_BENCHMARKS=OFF
cmake --build build -j"$jobs" --target vfa_cli
build/bin/vfa autoland --out runs/autoland "$@"
