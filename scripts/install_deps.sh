#!/usr/bin/env bash
# Installs the Debian (bookworm) packages needed to build and test pcl_symmatch, and any
# further packages named as arguments.
# Idempotent: when everything is already installed, apt is not touched at all.
set -euo pipefail

PACKAGES=(
  build-essential cmake
  libpcl-dev libeigen3-dev libflann-dev libboost-all-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # PCL's CMake config finds VTK, whose config finds MPI (C): listed explicitly although
  # libvtk9-dev already depends on it, so that a change there cannot break our configure.
  mpi-default-dev
  mpi-default-bin  # mpirun: data-parallel training and its test
  libspectra-dev  # header-only eigensolver on top of Eigen
  libopenblas-openmp-dev  # the products' other backend (SYMMATCH_BLAS=OpenBLAS), built by scripts/test.sh
)
# Extra packages for one purpose (scripts/fuzz.sh: clang) may be named as arguments.
PACKAGES+=("$@")
LOG="${SYMMATCH_DEPS_LOG:-${TMPDIR:-/tmp}/pcl_symmatch_install_deps.log}"

missing=()
for pkg in "${PACKAGES[@]}"; do
  status="$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)"
  [[ "$status" == installed ]] || missing+=("$pkg")
done
if (( ${#missing[@]} == 0 )); then
  echo "install_deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=()
if (( EUID != 0 )); then
  command -v sudo >/dev/null || { echo "install_deps: not root and no sudo; need: ${missing[*]}" >&2; exit 1; }
  SUDO=(sudo)
fi

fail() {
  echo "install_deps: $1 failed; last lines of $LOG:" >&2
  tail -n 30 "$LOG" >&2
  exit 1
}

echo "install_deps: installing ${missing[*]} (log: $LOG)"
: >"$LOG"
"${SUDO[@]}" apt-get update >>"$LOG" 2>&1 || fail "apt-get update"
# Name every package that has no candidate in the archive, rather than apt's first error.
# (Output captured first: `apt-cache | grep -q` would trip pipefail on SIGPIPE.)
for pkg in "${missing[@]}"; do
  policy="$(apt-cache policy "$pkg" 2>/dev/null)"
  [[ "$policy" =~ Candidate:\ [^\(] ]] || { echo "no candidate for $pkg" >>"$LOG"; fail "lookup of $pkg"; }
done
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y --no-install-recommends "${missing[@]}" >>"$LOG" 2>&1 || fail "apt-get install"
echo "install_deps: installed ${#missing[@]} package(s)"
