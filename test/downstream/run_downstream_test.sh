#!/usr/bin/env bash
# Usage: run_downstream_test.sh <build-dir> <work-dir> [consumer CXX flags]
# Installs the built pcl_symmatch into <work-dir>/prefix, then configures, builds and runs
# the consumer project beside this script against that prefix via find_package. A library
# built with sanitizers needs a consumer built with them (its flags as the third argument).
set -euo pipefail
[[ $# -eq 2 || $# -eq 3 ]] || { echo "usage: $0 <build-dir> <work-dir> [consumer CXX flags]" >&2; exit 2; }
BUILD_DIR="$1" WORK_DIR="$2" CONSUMER_FLAGS="${3:-}"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

# Start clean so a stale install or consumer cache can't hide a packaging bug.
rm -rf "$WORK_DIR/prefix" "$WORK_DIR/consumer-build"
cmake --install "$BUILD_DIR" --prefix "$WORK_DIR/prefix"
cmake -S "$HERE" -B "$WORK_DIR/consumer-build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$WORK_DIR/prefix" -DCMAKE_CXX_FLAGS="$CONSUMER_FLAGS"
cmake --build "$WORK_DIR/consumer-build" -j"$(nproc)"
"$WORK_DIR/consumer-build/consumer"
