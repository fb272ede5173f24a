#!/usr/bin/env bash
# The test job: install what is missing, build everything with warnings as errors, run the whole
# suite; build the unit tests again with AddressSanitizer + UndefinedBehaviorSanitizer and run
# them; install vfa to a temporary prefix, move it, and build and run an outside consumer
# project against the moved copy.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
scripts/install_deps.sh
jobs=$(nproc)

echo "== Release build and full test suite"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DVFA_WERROR=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

# The portable code path (-DVFA_NATIVE=OFF) is the one instrumented, so it is tested too.
echo "== ASan + UBSan build of the unit tests (portable, no -march=native)"
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVFA_SANITIZE=ON -DVFA_WERROR=ON \
      -DVFA_NATIVE=OFF \
      -DVFA_BUILD_BENCHMARKS=OFF -DVFA_BUILD_EXPERIMENTS=OFF
cmake --build build-sanitize -j"$jobs"
# Any sanitizer report aborts the test binary, which fails its test.
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
ctest --test-dir build-sanitize --output-on-failure -j"$jobs" -L unit

echo "== Install, relocate, and build an outside project against it"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install build --prefix "$work/first"
mv "$work/first" "$work/moved"
if grep -rl "$root" "$work/moved/lib"/*/cmake "$work/moved/lib/cmake" 2>/dev/null; then
  echo "installed CMake package names the build tree" >&2
  exit 1
fi
# The consumer is built without vfa's -march=native, as an outside program would be.
cmake -S tests/cmake_export -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/moved" \
      -DCMAKE_BUILD_TYPE=Release
cmake --build "$work/consumer" -j"$jobs"
"$work/consumer/vfa_consumer"
echo "== all tests passed"
