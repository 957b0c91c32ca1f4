#!/usr/bin/env bash
# Builds the dronerl image from deploy/Dockerfile with podman, on a machine without an image
# registry (the base image comes from deploy/container-base.sh), and tags it IMAGE (default
# localhost/dronerl:dev) and its build stage IMAGE's name + "-build". One build at a time (a
# lock); podman's layer cache keys the compile on the build context's content (.dockerignore
# keeps tests, scripts and docs out), so a second call on an unchanged tree takes seconds. JOBS
# bounds the compile's parallelism (default: all cores) by the cores the build may use
# (--cpuset-cpus: nproc in the build sees JOBS), which leaves the cache key alone. Prints the
# image's and the build stage's sizes. Root only (rootful podman).
#   deploy/container-image.sh [IMAGE]
set -euo pipefail
cd "$(dirname "$0")/.."
export CONTAINERS_CONF=${CONTAINERS_CONF:-$PWD/deploy/containers.conf}
IMAGE=${1:-localhost/dronerl:dev}
BUILD_IMAGE=${IMAGE%%:*}-build:${IMAGE##*:}
JOBS=${JOBS:-$(nproc)}

exec 9> /var/tmp/dronerl-container-image.lock
flock 9
bash deploy/container-base.sh
start=$(date +%s)
build() {
  podman build --pull=never --network host --cpuset-cpus "0-$((JOBS - 1))" -f deploy/Dockerfile "$@" .
}
build -t "$IMAGE" > /var/tmp/dronerl-container-image.log 2>&1 ||
  { tail -n 40 /var/tmp/dronerl-container-image.log; exit 1; }
build --target build -t "$BUILD_IMAGE" >> /var/tmp/dronerl-container-image.log 2>&1 ||
  { tail -n 40 /var/tmp/dronerl-container-image.log; exit 1; }
size() { podman image inspect --format '{{.Size}}' "$1"; }
echo "container-image: $IMAGE built in $(($(date +%s) - start)) s (JOBS=$JOBS):" \
  "$(($(size "$IMAGE") / 1000000)) MB; build stage $BUILD_IMAGE $(($(size "$BUILD_IMAGE") / 1000000)) MB"
