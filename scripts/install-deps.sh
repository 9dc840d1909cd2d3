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
  libnlopt-dev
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
  # the Python package: bindings, its tests and examples
  python3-dev pybind11-dev pybind11-json-dev python3-pytest python3-matplotlib
  # export parsers used by tests (flight stacks, URDF, glTF)
  lua5.4 liburdfdom-dev liburdfdom-tools libtinygltf-dev
  # simulators: MuJoCo (the MJCF export and `simulate --engine mujoco`), libsdformat and `ign sdf`
  # (the SDF export for Gazebo; ign sdf -p also converts the URDF)
  libmujoco-dev libsdformat-dev ignition-tools
  # `dodeca serve`: cpp-httplib (Debian builds it with TLS, gzip and brotli, whose headers it includes)
  libcpp-httplib-dev libssl-dev zlib1g-dev libbrotli-dev
  # dodeca-mpi, the optimize search as islands on MPI processes (mpirun, mpicxx)
  libopenmpi-dev openmpi-bin
  # the designer's browser tests: Chromium and a font for readable screenshots
  chromium fonts-liberation
  # the generated C allocator (`dodeca export --format c`) on a Cortex-M7: the bare-metal cross
  # compiler, its C library (newlib, semihosting), and the board model it runs on
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
)
# node and npm build the designer page (web/); Debian's only when the machine has none.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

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

# The page's npm packages from the committed lock file (nothing downloads a browser).
npm_ci() {
  local web
  web="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/web"
  if command -v npm >/dev/null 2>&1 && { [ ! -f "$web/node_modules/.package-lock.json" ] ||
       [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; }; then
    echo "install-deps: npm ci in web/"
    (cd "$web" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  npm_ci
  exit 0
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
npm_ci
echo "install-deps: done"
