#!/usr/bin/env bash
# The main job on example input, from a fresh machine: installs the dependencies, builds the
# programs, writes two synthetic figures in different poses, matches them and finds the
# left/right symmetry of the first. Output folder: $1, or demo_output/ under the repository.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD_DIR="${SYMMATCH_BUILD_DIR:-$ROOT/build}"
OUT="${1:-$ROOT/demo_output}"

scripts/install_deps.sh
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target pcl_symmatch_figure pcl_symmatch_match pcl_symmatch_symmetry >/dev/null
mkdir -p "$OUT"
APPS="$BUILD_DIR/apps"

# Same -seed and -points: point i of one figure is point i of the other (the true map is the identity).
"$APPS/pcl_symmatch_figure" -pose 11 -symmetry "$OUT/figure_a.symmetry.txt" "$OUT/figure_a.ply"
"$APPS/pcl_symmatch_figure" -pose 12 "$OUT/figure_b.ply"
seq 0 2999 >"$OUT/a_to_b.truth.txt"
"$APPS/pcl_symmatch_match" -map "$OUT/a_to_b.map.txt" -colored "$OUT/a_to_b.ply" -truth "$OUT/a_to_b.truth.txt" \
  "$OUT/figure_a.ply" "$OUT/figure_b.ply"
"$APPS/pcl_symmatch_symmetry" -map "$OUT/a_symmetry.map.txt" -colored "$OUT/a_symmetry.ply" \
  -truth "$OUT/figure_a.symmetry.txt" "$OUT/figure_a.ply"
echo "open $OUT/a_to_b.ply and $OUT/a_symmetry.ply in a viewer (e.g. pcl_viewer) to see the maps"
