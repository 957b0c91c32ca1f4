#!/usr/bin/env bash
# Installs every Debian 12 package dronerl needs to build, test and draw its pictures (ffmpeg:
# the .mp4 flight replays of `dronerl replay`). libjs-d3: the dashboard's charting library,
# embedded in dronerl-learner at build time; chromium: the dashboard's browser test
# (tests/system/dashboard_browser_test.py, headless).
# Idempotent: installs only what is missing. Run as root (or with sudo).
#   deploy/install-deps.sh [--main-job | --containers | --fuzz | --lint]
# --main-job: only what configuring, building and running the main job needs
# (deploy/run-main-job.sh): the test-only daemons and clients (Slurm, munge, Prometheus, pytest,
# python3-zmq, python3-yaml, chromium) are left for the test command, which installs the whole
# list.
# --containers adds what the container tests need (tests/cluster/containers_test.sh,
# kube_play_test.sh): podman with runc, netavark, aardvark-dns (names on a podman network) and
# iptables, catatonit (the pause binary of `podman kube play`'s pod), and debootstrap for the
# base image (deploy/container-base.sh).
# --fuzz: only what deploy/fuzz.sh adds (Debian's clang 14 and its libFuzzer/sanitizer runtimes).
# --lint adds clang-format and clang-tidy (deploy/format-and-lint.sh, run by .ci/run).
# Packages are installed with --no-install-recommends, so a recommended package that a test
# needs is named here itself: podman only recommends catatonit. The other recommends were read
# with `apt-cache depends --recommends` and are not needed: podman's buildah, fuse-overlayfs,
# slirp4netns, uidmap, dumb-init, dbus-user-session (the container tests run rootful podman on
# kernel overlayfs), runc's criu, iptables' nftables (netavark uses iptables), debootstrap's
# gnupg/debian-archive-keyring/arch-test (the keyring is part of every Debian install),
# prometheus' node exporter, python3-matplotlib's python3-tk (tools/plots.py draws with Agg),
# git's ca-certificates/less/patch/ssh-client, python3-pytest's pygments; cmake's gcc/make,
# netavark's aardvark-dns, pybind11-dev's libeigen3-dev, libzmq3-dev's cppzmq-dev and
# python3-pybind11's python3-numpy are in the lists anyway.
# DRONERL_WITH_TORCH=1 also installs python3-torch (~570 MB with its dependencies) for the
# README's PyTorch example; without it, that example's test skips.
set -euo pipefail
fuzz_packages=(clang libclang-rt-14-dev)
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libbullet-dev libzmq3-dev cppzmq-dev libprotobuf-dev protobuf-compiler
  libspdlog-dev libgtest-dev libyaml-cpp-dev libcli11-dev
  python3 python3-matplotlib python3-zmq ffmpeg
  slurmctld slurmd slurm-client munge iproute2 python3-yaml
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest
  libcpp-httplib-dev nlohmann-json3-dev prometheus libjs-d3 chromium
)
if [ "${1:-}" = "--main-job" ]; then
  test_only=" slurmctld slurmd slurm-client munge prometheus python3-pytest python3-zmq python3-yaml chromium "
  kept=()
  for p in "${packages[@]}"; do [[ "$test_only" == *" $p "* ]] || kept+=("$p"); done
  packages=("${kept[@]}")
fi
if [ "${1:-}" = "--containers" ]; then
  packages+=(podman runc netavark aardvark-dns iptables catatonit debootstrap)
fi
if [ "${1:-}" = "--fuzz" ]; then packages=(build-essential cmake pkg-config "${fuzz_packages[@]}"
  libprotobuf-dev protobuf-compiler libyaml-cpp-dev libzmq3-dev libspdlog-dev); fi
if [ "${1:-}" = "--lint" ]; then packages+=(clang-format clang-tidy); fi
if [ "${DRONERL_WITH_TORCH:-0}" = 1 ]; then packages+=(python3-torch); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
