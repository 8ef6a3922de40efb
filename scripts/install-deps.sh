#!/usr/bin/env bash
# Installs the Debian 12 packages arches needs, only those missing. Safe to run repeatedly.
#   scripts/install-deps.sh              build, test and plotting dependencies
#   scripts/install-deps.sh --docker     also the Docker engine, compose v1 and debootstrap
#   scripts/install-deps.sh --build-only what compiling the executables needs (docker/Dockerfile)
#   scripts/install-deps.sh --fuzz       also clang and its libFuzzer/sanitizer runtimes (scripts/fuzz.sh)
set -euo pipefail

# One list for every place that installs: the image's build stage uses --build-only.
build_packages=(
  build-essential cmake pkg-config
  libeigen3-dev libprotobuf-dev protobuf-compiler
  libzmq3-dev cppzmq-dev libsqlite3-dev
  libcli11-dev libspdlog-dev libfmt-dev
)
# pybind11-dev and python3-dev build the optional Python module (pymodule/); CMake skips it without
# them, so the image's --build-only build goes without.
test_packages=(
  sqlite3 libgtest-dev libgmock-dev libbenchmark-dev clang-format
  python3 python3-protobuf python3-numpy python3-matplotlib python3-zmq
  pybind11-dev python3-dev
)
case "${1:-}" in
  "") packages=("${build_packages[@]}" "${test_packages[@]}") ;;
  --docker) packages=("${build_packages[@]}" "${test_packages[@]}" docker.io docker-compose debootstrap iproute2) ;;
  --build-only) packages=("${build_packages[@]}") ;;
  --fuzz) packages=("${build_packages[@]}" "${test_packages[@]}" clang libclang-rt-14-dev) ;;
  *) echo "[deps] error: unknown option '$1' (--docker, --build-only or --fuzz)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "[deps] all ${#packages[@]} packages present"
  exit 0
fi

sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "[deps] error: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
echo "[deps] installing: ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
