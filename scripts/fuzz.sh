#!/usr/bin/env bash
# Builds the fuzz targets of fuzz/ with clang's libFuzzer (+ ASan + UBSan) and runs each for
# a while, from the seed corpus fuzz_make_corpus writes. Usage:
#   scripts/fuzz.sh [SECONDS_PER_TARGET (default 600)] [TARGET...]
# Targets: model_file checkpoint vts shape_pcd shape_ply shape_obj shape_off (default: all).
# Build dir: $SYMMATCH_FUZZ_DIR (default build-fuzz/ under the repo root). The targets run
# $(nproc) at a time. Whatever breaks a reader is left in <build>/findings/<target>/: make it a
# fixed bug with a regression input in fuzz/regressions/<target>/. Exits non-zero if any
# target found something.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_PER_TARGET="${1:-600}"
[[ "$SECONDS_PER_TARGET" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: seconds must be a number, got '$SECONDS_PER_TARGET'" >&2; exit 2; }
shift $(( $# > 0 ? 1 : 0 ))
TARGETS=("$@")
(( ${#TARGETS[@]} > 0 )) || TARGETS=(model_file checkpoint vts shape_pcd shape_ply shape_obj shape_off)
BUILD="${SYMMATCH_FUZZ_DIR:-$ROOT/build-fuzz}"

"$ROOT/scripts/install_deps.sh" clang libomp-dev
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSYMMATCH_FUZZ=ON \
  -DSYMMATCH_BUILD_TESTS=OFF -DSYMMATCH_BUILD_BENCHMARKS=OFF >"$BUILD.configure.log" 2>&1 \
  || { tail -n 30 "$BUILD.configure.log" >&2; exit 1; }
cmake --build "$BUILD" -j"$(nproc)" --target fuzz_make_corpus "${TARGETS[@]/#/fuzz_}"
"$BUILD/fuzz/fuzz_make_corpus" "$BUILD/seeds"

run_target() {
  local target="$1" corpus="$BUILD/corpus/$1" findings="$BUILD/findings/$1"
  mkdir -p "$corpus" "$findings"
  # The growing corpus comes first (libFuzzer adds to the first folder); seeds and past
  # findings are read from.
  local inputs=("$corpus" "$BUILD/seeds/$target")
  [[ -d "$ROOT/fuzz/regressions/$target" ]] && inputs+=("$ROOT/fuzz/regressions/$target")
  # Leaks are not reported: OpenMP's and PCL's static state look like leaks at exit.
  ASAN_OPTIONS=detect_leaks=0 "$BUILD/fuzz/fuzz_$target" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 \
    -rss_limit_mb=4096 -max_len=65536 -artifact_prefix="$findings/" -print_final_stats=1 "${inputs[@]}" \
    >"$BUILD/fuzz_$target.log" 2>&1
}

failed=()
running=0
for target in "${TARGETS[@]}"; do
  run_target "$target" &
  running=$((running + 1))
  if (( running >= $(nproc) )); then wait -n || true; running=$((running - 1)); fi
done
wait || true
for target in "${TARGETS[@]}"; do
  runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$BUILD/fuzz_$target.log" | grep -o '[0-9]*$' || echo '?')"
  found="$(find "$BUILD/findings/$target" -type f | wc -l)"
  echo "fuzz_$target: $runs inputs in ${SECONDS_PER_TARGET} s, $found finding(s) (log: $BUILD/fuzz_$target.log)"
  (( found == 0 )) || failed+=("$target")
done
if (( ${#failed[@]} > 0 )); then
  echo "fuzz.sh: findings for ${failed[*]}: see $BUILD/findings/" >&2
  exit 1
fi
