#!/usr/bin/env bash
# Installs the Debian 12 packages arches needs, only those missing. Safe to run repeatedly.
#   scripts/install-deps.sh            build, test and plotting dependencies
#   scripts/install-deps.sh --docker   also the Docker engine, compose v1 and debootstrap
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libprotobuf-dev protobuf-compiler
  libzmq3-dev cppzmq-dev libsqlite3-dev sqlite3
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libspdlog-dev libfmt-dev
  python3 python3-protobuf python3-numpy python3-matplotlib python3-zmq
)
if [[ "${1:-}" == "--docker" ]]; then
  packages+=(docker.io docker-compose debootstrap iproute2)
fi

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
