#!/usr/bin/env bash
# The project's test command: install deps, configure (Release), build, run ctest.
# Build dir: build/ under the repo root, or $SYMMATCH_BUILD_DIR. Exits with ctest's status.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD_DIR="${SYMMATCH_BUILD_DIR:-$ROOT/build}"

scripts/install_deps.sh
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j"$(nproc)"
exec ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 600
