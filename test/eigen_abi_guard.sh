#!/usr/bin/env bash
# Usage: eigen_abi_guard.sh <c++ compiler> <include dirs, ;-separated> <header>...
# Compiles each public header on its own for an AVX-512 CPU, without the library's Eigen
# definitions: a header that brings in Eigen must stop the compile with eigen_abi.h's error (a
# program that compiled would crash at run time). Then all of them together, with the
# definitions, must compile, so that the error seen is the guard's and nothing else's.
set -u
(( $# >= 3 )) || { echo "usage: $0 <c++ compiler> <include dirs> <header>..." >&2; exit 2; }
cxx="$1"
IFS=';' read -r -a dirs <<< "$2"
shift 2
flags=(-std=c++17 -fsyntax-only -march=skylake-avx512 -x c++)
for d in "${dirs[@]}"; do [[ -n "$d" ]] && flags+=(-I "$d"); done
guard="Eigen's alignment differs from the library's and PCL's"
failed=0 guarded=0
# The first error ends each compile (-Wfatal-errors): the guard's, where it stops the header,
# comes before the rest of PCL and Eigen is read, which took seconds per header for nothing.
for header in "$@"; do
  output="$(printf '#include <%s>\n#ifndef EIGEN_WORLD_VERSION\n#error no_eigen_included\n#endif\n' "$header" |
    "$cxx" "${flags[@]}" -Wfatal-errors - 2>&1)"
  if [[ "$output" == *"$guard"* ]]; then
    guarded=$((guarded + 1))
  elif [[ "$output" != *no_eigen_included* ]]; then
    printf 'FAIL %s: compiles for AVX-512 with Eigen but without the guard stopping it:\n%s\n' "$header" "$output"
    failed=1
  fi
done
all="$(for header in "$@"; do printf '#include <%s>\n' "$header"; done)"
if ! output="$(printf '%s\n' "$all" |
  "$cxx" "${flags[@]}" -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1 - 2>&1)"; then
  printf 'FAIL: the headers do not compile for AVX-512 with the definitions:\n%s\n' "$output"
  failed=1
fi
if (( guarded == 0 )); then
  echo "FAIL: no header was stopped by the guard"
  failed=1
fi
(( failed == 0 )) && echo "ok: $guarded of $# headers stop a mismatched compile, the others include no Eigen"
exit $failed
