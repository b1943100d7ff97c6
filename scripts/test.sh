#!/usr/bin/env bash
# The project's test command: install deps, configure (Release), build, run ctest; then
# build the sanitizer configuration (AddressSanitizer + UBSan, products by OpenBLAS) and run
# its part of the suite there (label sanitize_ci; doc/robustness.md). SYMMATCH_SANITIZE_ALL=1
# runs the whole suite there instead; SYMMATCH_SANITIZE_ALL=0 leaves the sanitizer build out.
# Build dirs: build/ and build-sanitize/ under the repo root, or $SYMMATCH_BUILD_DIR and
# $SYMMATCH_SANITIZE_BUILD_DIR. Exits non-zero if any test fails.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD_DIR="${SYMMATCH_BUILD_DIR:-$ROOT/build}"
SANITIZE_DIR="${SYMMATCH_SANITIZE_BUILD_DIR:-$ROOT/build-sanitize}"
SANITIZE_ALL="${SYMMATCH_SANITIZE_ALL:-}"
# Builds and test suites alike run one job per core (the suites are independent; the threaded
# ones ask for their own counts).
JOBS="$(nproc)"

scripts/install_deps.sh
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j"$JOBS"
ctest --test-dir "$BUILD_DIR" -j"$JOBS" --output-on-failure --timeout 600
[[ "$SANITIZE_ALL" == 0 ]] && exit 0

# This build is the longest part of the command, so it is made for compile time: line tables
# (-g1) are all the sanitizers' reports need, -O1 compiles PCL's templates in about two thirds
# of -O2's time for a tenth more test time, and a unity build compiles the library's sources
# in batches, each of PCL's and Eigen's instantiations once per batch instead of once per
# source. The Release build above stays one source at a time, so a missing include still
# fails there. It computes its products with OpenBLAS (SYMMATCH_BLAS), so that the suites of
# the numeric core run on both backends, Eigen (the default) above and OpenBLAS here.
cmake -S . -B "$SANITIZE_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_UNITY_BUILD=ON -DSYMMATCH_SANITIZE=ON -DSYMMATCH_BUILD_BENCHMARKS=OFF -DSYMMATCH_BLAS=OpenBLAS
# Whole stacks, so that the suppressions (Open MPI's own allocations) match.
export LSAN_OPTIONS="suppressions=$ROOT/test/lsan.supp:fast_unwind_on_malloc=0"
export UBSAN_OPTIONS="print_stacktrace=1"
if [[ "$SANITIZE_ALL" == 1 ]]; then
  cmake --build "$SANITIZE_DIR" -j"$JOBS"
  exec ctest --test-dir "$SANITIZE_DIR" -j"$JOBS" --output-on-failure --timeout 1800
fi
cmake --build "$SANITIZE_DIR" -j"$JOBS" --target sanitize_ci
# The two short trainings of test_training_step take 7 and 2 minutes under the sanitizers,
# the second alone on one core while the other ran all the rest; the Release run above
# covers them, and their code is covered here by the steps' gradient checks
# (SYMMATCH_SANITIZE_ALL=1 runs them here too).
exec ctest --test-dir "$SANITIZE_DIR" -j"$JOBS" -L sanitize_ci -E "TrainingStep\.ShortTraining.*LearnsTheMap" \
  --output-on-failure --timeout 1200
