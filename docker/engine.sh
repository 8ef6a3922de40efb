#!/usr/bin/env bash
# Starts (or stops) a private Docker engine for CI and local checks on machines without systemd,
# following ../shared/docs/DOCKER.md: own socket and roots, host firewall untouched.
#   source <(docker/engine.sh start)   prints the DOCKER_HOST export
#   docker/engine.sh stop
set -euo pipefail
root=${ARCHES_DOCKER_ROOT:-/tmp/arches-docker}
sock=$root/docker.sock

start() {
  mkdir -p "$root"
  if [[ -S $sock ]] && DOCKER_HOST=unix://$sock docker info >/dev/null 2>&1; then
    echo "export DOCKER_HOST=unix://$sock"
    return
  fi
  dockerd --data-root="$root/data" --exec-root="$root/exec" --pidfile="$root/dockerd.pid" \
    --host="unix://$sock" --storage-driver=overlay2 --iptables=false --ip-forward=false \
    >"$root/dockerd.log" 2>&1 &
  for _ in $(seq 1 60); do
    DOCKER_HOST=unix://$sock docker info >/dev/null 2>&1 && { echo "export DOCKER_HOST=unix://$sock"; return; }
    sleep 0.5
  done
  echo "[docker] engine did not start; see $root/dockerd.log" >&2
  tail -20 "$root/dockerd.log" >&2
  exit 1
}

stop() {
  [[ -f $root/dockerd.pid ]] || return 0
  local pid
  pid=$(cat "$root/dockerd.pid")
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
  umount "$root/exec/netns/default" 2>/dev/null || true
  ip link del docker0 2>/dev/null || true
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop" >&2; exit 2 ;;
esac
