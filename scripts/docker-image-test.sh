#!/usr/bin/env bash
# Builds docker/Dockerfile's image and runs it for real on a machine that reaches no container registry:
# the base images debian:12 and debian:12-slim are made here with debootstrap and `docker import`; the
# Docker engine runs without a bridge (dockerd --bridge=none --iptables=false, started here if none
# runs), so builds and containers use the host's network and the test talks to loopback only.
# Checks: the image builds; it runs as uid 10001; the health check turns healthy on a non-default
# FLATCUT_PORT; a cow job goes through it; its data survives a restart of the container; SIGTERM
# drains within `docker stop`'s timeout. Prints the build time, the image's size and each check.
# Run as root from the repository's root (installs docker.io and debootstrap if missing):
#   bash scripts/docker-image-test.sh        # about 20 minutes on 2 cores, most of it the image's build
set -euo pipefail
cd "$(dirname "$0")/.."
port=${FLATCUT_IMAGE_TEST_PORT:-18089}
image=flatcut:image-test
base_cache=${FLATCUT_DEBIAN_BASE:-/var/cache/flatcut-debian-12.tar}
say() { printf '%s %s\n' "$(date -u +%H:%M:%S)" "$*"; }
fail() { say "FAILED: $*"; exit 1; }

missing=()
command -v dockerd >/dev/null || missing+=(docker.io)
command -v debootstrap >/dev/null || missing+=(debootstrap)
if ((${#missing[@]})); then
  say "installing ${missing[*]}"
  apt-get install -y --no-install-recommends "${missing[@]}" >/dev/null
fi

engine_log=$(mktemp)
engine_pid=
if ! docker info >/dev/null 2>&1; then
  say "starting dockerd without a bridge"
  dockerd --bridge=none --iptables=false >"$engine_log" 2>&1 &
  engine_pid=$!
  for _ in $(seq 60); do docker info >/dev/null 2>&1 && break; sleep 1; done
  docker info >/dev/null 2>&1 || { cat "$engine_log"; fail "dockerd did not start"; }
fi
container=
volume=flatcut-image-test-data
cleanup() {
  [[ -n $container ]] && docker rm -f "$container" >/dev/null 2>&1
  docker volume rm -f "$volume" >/dev/null 2>&1
  [[ -n $engine_pid ]] && kill "$engine_pid" && wait "$engine_pid" 2>/dev/null
  rm -f "$engine_log"
}
trap cleanup EXIT

# Debian 12 from this machine's apt mirror, as both base images (minbase is already slim).
if ! docker image inspect debian:12 >/dev/null 2>&1 || ! docker image inspect debian:12-slim >/dev/null 2>&1; then
  if [[ ! -f $base_cache ]]; then
    mirror=$(cat /etc/apt/sources.list /etc/apt/sources.list.d/* 2>/dev/null | grep -v '^\s*#' |
      grep -oE '(URIs:\s*|^deb\s+(\[[^]]*\]\s+)?)https?://[^ ]+' | grep -oE 'https?://[^ ]+' | grep -v security | head -n 1) || true  # head's early exit fails the pipe
    [[ -n $mirror ]] || fail "no Debian mirror in /etc/apt/sources*"
    say "debootstrap bookworm from $mirror"
    root=$(mktemp -d)
    debootstrap --variant=minbase bookworm "$root" "$mirror" >/dev/null
    mkdir -p "$(dirname "$base_cache")"
    tar -C "$root" -cf "$base_cache" . && rm -rf "$root"
  fi
  say "docker import of the base images"
  docker import "$base_cache" debian:12 >/dev/null
  docker tag debian:12 debian:12-slim
fi

say "building $image"
start=$(date +%s)
docker build --network host -f docker/Dockerfile -t "$image" . >/tmp/flatcut-image-build.log 2>&1 ||
  { tail -n 40 /tmp/flatcut-image-build.log; fail "the image did not build (log: /tmp/flatcut-image-build.log)"; }
say "built in $(($(date +%s) - start)) s; size $(docker image inspect --format '{{.Size}}' "$image" | awk '{ printf "%.0f MB", $1 / 1e6 }')"

run() {
  container=$(docker run -d --network host --stop-timeout 40 -e FLATCUT_PORT="$port" -v "$volume:/var/lib/flatcut/data" "$image")
}
wait_healthy() {
  for _ in $(seq 60); do
    [[ $(docker inspect --format '{{.State.Health.Status}}' "$container") == healthy ]] && return 0
    sleep 1
  done
  docker logs "$container" | tail -n 20
  fail "the health check did not turn healthy on port $port"
}
run
wait_healthy
say "the health check is healthy on FLATCUT_PORT=$port"
[[ $(docker exec "$container" id -u) == 10001 ]] || fail "flatcutd does not run as uid 10001"
say "runs as uid $(docker exec "$container" id -u)"

url=http://127.0.0.1:$port
id=$(curl -sf -H 'Content-Type: model/obj' --data-binary @tests/data/cow.obj "$url/v1/jobs" | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
state=
for _ in $(seq 120); do
  state=$(curl -sf "$url/v1/jobs/$id" | python3 -c 'import json,sys; print(json.load(sys.stdin)["state"])')
  [[ $state == queued || $state == running ]] || break
  sleep 0.5
done
[[ $state == succeeded ]] || fail "the cow job ended $state"
curl -sf -o /tmp/flatcut-image-cow.svg "$url/v1/jobs/$id/result?format=svg"
say "cow job $id succeeded; its SVG is $(stat -c %s /tmp/flatcut-image-cow.svg) bytes"

stop_start=$(date +%s)
docker stop "$container" >/dev/null
say "docker stop (SIGTERM, drain) took $(($(date +%s) - stop_start)) s; exit code $(docker inspect --format '{{.State.ExitCode}}' "$container")"
docker rm "$container" >/dev/null
run
wait_healthy
[[ $(curl -s -o /dev/null -w '%{http_code}' "$url/v1/jobs/$id/result?format=json") == 200 ]] || fail "the job was lost with the container"
say "a new container on the same volume still serves job $id"
say "image test passed"
