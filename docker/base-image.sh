#!/usr/bin/env bash
# Makes the image `debian:bookworm-slim` locally with debootstrap when it cannot be pulled (these
# machines reach Debian's archive but not Docker Hub), so the Dockerfile stays what users build.
set -euo pipefail
image=debian:bookworm-slim
if docker image inspect "$image" >/dev/null 2>&1; then
  echo "[docker] $image present"
  exit 0
fi
if timeout 20 docker pull "$image" >/dev/null 2>&1; then
  echo "[docker] pulled $image"
  exit 0
fi
mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
mirror=${mirror:-http://deb.debian.org/debian}
rootfs=$(mktemp -d /tmp/arches-rootfs.XXXXXX)
trap 'rm -rf "$rootfs"' EXIT
echo "[docker] building $image with debootstrap from $mirror"
debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >/dev/null
tar -C "$rootfs" -c . | docker import - "$image" >/dev/null
echo "[docker] imported $image"
