#!/bin/sh
# Whole-process wall time of pcl_symmatch_match against a plain PCL program (bench_fpfh_match:
# normals + FPFH + kd-tree correspondences) on the same two shapes, the two run alternately,
# with no thread variables set; then pcl_symmatch_match again with OMP_NUM_THREADS set to the
# core count, which must not be faster (threads oversubscribed when it is unset). Prints the
# medians and their ratios.
#
#   bench/compare_match.sh BUILD_DIR SOURCE TARGET [ROUNDS]
#
# SOURCE and TARGET: .pcd, .ply or .off (an .off is first written as an ASCII .ply of its
# vertices, which both programs then read). ROUNDS: runs of each program (default 5).
set -eu
if [ $# -lt 3 ]; then
  echo "usage: $0 BUILD_DIR SOURCE TARGET [ROUNDS]" >&2
  exit 1
fi
build=$1 rounds=${4:-5}
for program in "$build/apps/pcl_symmatch_match" "$build/bench/bench_fpfh_match"; do
  [ -x "$program" ] || { echo "error: $program is not built" >&2; exit 1; }
done
unset OMP_NUM_THREADS OMP_THREAD_LIMIT OMP_DYNAMIC OMP_NESTED OMP_MAX_ACTIVE_LEVELS 2> /dev/null || true
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# An .off file's vertices as an ASCII .ply; other files as they are.
asCloud () {
  case $1 in
  *.off)
    out="$work/$2.ply"
    awk 'NR == 1 { next }
         /^#/ || NF == 0 { next }
         !counts { n = $1; counts = 1; print "ply\nformat ascii 1.0\nelement vertex " n \
                   "\nproperty float x\nproperty float y\nproperty float z\nend_header"; next }
         written < n { print $1, $2, $3; written++ }' "$1" > "$out"
    echo "$out" ;;
  *) echo "$1" ;;
  esac
}
source=$(asCloud "$2" source)
target=$(asCloud "$3" target)

# Milliseconds of wall time of one run (output discarded; a failing run stops the script).
wall () {
  start=$(date +%s%N)
  "$@" > /dev/null
  end=$(date +%s%N)
  echo $(( (end - start) / 1000000 ))
}
median () {
  sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

cores=$(nproc)
: > "$work/learned"
: > "$work/fpfh"
: > "$work/learned_set"
i=0
while [ $i -lt "$rounds" ]; do
  wall "$build/apps/pcl_symmatch_match" -map "$work/map.txt" "$source" "$target" >> "$work/learned"
  wall "$build/bench/bench_fpfh_match" "$source" "$target" >> "$work/fpfh"
  OMP_NUM_THREADS=$cores wall "$build/apps/pcl_symmatch_match" -map "$work/map.txt" "$source" "$target" \
    >> "$work/learned_set"
  i=$((i + 1))
done
learned=$(median < "$work/learned")
fpfh=$(median < "$work/fpfh")
learned_set=$(median < "$work/learned_set")
echo "pcl_symmatch_match:                      $learned ms (median of $rounds)"
echo "bench_fpfh_match (normals + FPFH + tree): $fpfh ms"
echo "pcl_symmatch_match, OMP_NUM_THREADS=$cores:  $learned_set ms"
awk -v a="$learned" -v b="$fpfh" -v c="$learned_set" \
  'BEGIN { printf "learned / FPFH: %.2f; unset / OMP_NUM_THREADS set: %.2f\n", a / b, a / c }'
