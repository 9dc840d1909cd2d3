#!/usr/bin/env bash
# Installs every Debian package dodeca's build, tests, benchmarks and demo need.
# Idempotent: quiet (and offline) when everything is already present.
# With --fuzz, also the clang toolchain of `make fuzz` (libFuzzer); the ordinary build needs no clang.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config
  # linear algebra and sparse / eigen solvers; OpenBLAS is the BLAS/LAPACK of CHOLMOD's supernodal
  # factorisation and solves (linked explicitly by cmake/deps_structure.cmake) and of numpy/scipy
  libeigen3-dev libsuitesparse-dev libspectra-dev libopenblas-dev
  # optimisation back-ends (Sections III and V)
  coinor-libipopt-dev libsdp-dev coinor-libcbc-dev coinor-libclp-dev coinor-libcoinutils-dev coinor-libosi-dev coinor-libcgl-dev
  # special functions, geometry
  libboost-dev libqhull-dev
  # CLI, JSON
  libcli11-dev nlohmann-json3-dev
  # pictures
  libcairo2-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # independent oracles used by tests and benchmarks
  python3 python3-numpy python3-scipy python3-cvxopt
  # export parsers used by tests (flight stacks, URDF, glTF)
  lua5.4 liburdfdom-dev libtinygltf-dev
)

# `make fuzz` only: clang++ and its runtime libraries (libFuzzer, sanitizers).
FUZZ_PACKAGES=(clang libclang-rt-dev)
if [ "${1:-}" = "--fuzz" ]; then
  PACKAGES=("${FUZZ_PACKAGES[@]}")
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
