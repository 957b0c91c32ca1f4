#!/usr/bin/env bash
# Makes the local Debian 12 base image that deploy/Dockerfile starts FROM, on a machine with
# podman but no image registry: debootstrap (minbase) from the Debian mirror apt already uses,
# then `podman import`, tagged docker.io/library/debian:12 and :12-slim so that FROM resolves
# with `podman build --pull=never`. Idempotent: does nothing when both tags exist. Root only.
#   deploy/container-base.sh          (DRONERL_DEBIAN_MIRROR=URL overrides the mirror)
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
export CONTAINERS_CONF=${CONTAINERS_CONF:-$HERE/containers.conf}
SUITE=bookworm
TAGS=(docker.io/library/debian:12 docker.io/library/debian:12-slim)

if podman image exists "${TAGS[0]}" && podman image exists "${TAGS[1]}"; then
  echo "container-base: ${TAGS[*]} present"
  exit 0
fi
[ "$(id -u)" -eq 0 ] || { echo "container-base: needs root (debootstrap, rootful podman)" >&2; exit 1; }
command -v debootstrap > /dev/null || { echo "container-base: no debootstrap; run deploy/install-deps.sh --containers" >&2; exit 1; }

# The URI that serves suite $1 (exactly) to apt, from one-line and deb822 sources.
apt_uri_for_suite() {
  local suite=$1 f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk -v s="$suite" '$1 == "deb" { i = 2; if ($2 ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
                          if ($(i + 1) == s) { print $i; exit } }' "$f"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk -v s="$suite" 'BEGIN { RS = ""; FS = "\n" }
      { uri = ""; ok = 0; deb = 1
        for (i = 1; i <= NF; i++) {
          if ($i ~ /^Types:/ && $i !~ /[ \t]deb([ \t]|$)/) deb = 0
          if ($i ~ /^URIs:/) { split($i, a, /[ \t]+/); uri = a[2] }
          if ($i ~ /^Suites:/) { n = split($i, a, /[ \t]+/); for (j = 2; j <= n; j++) if (a[j] == s) ok = 1 }
        }
        if (deb && ok && uri != "") { print uri; exit } }' "$f"
  done
}
MIRROR=${DRONERL_DEBIAN_MIRROR:-$(apt_uri_for_suite "$SUITE" | head -n 1)}
SECURITY=$(apt_uri_for_suite "$SUITE-security" | head -n 1)
[ -n "$MIRROR" ] || { echo "container-base: apt has no source for $SUITE; set DRONERL_DEBIAN_MIRROR" >&2; exit 1; }
echo "container-base: debootstrap --variant=minbase $SUITE from $MIRROR"

ROOT=$(mktemp -d /var/tmp/dronerl-debian-rootfs.XXXXXX)
trap 'rm -rf "$ROOT"' EXIT
start=$(date +%s)
debootstrap --variant=minbase "$SUITE" "$ROOT" "$MIRROR" > "$ROOT.log" 2>&1 ||
  { tail -n 20 "$ROOT.log"; rm -f "$ROOT.log"; exit 1; }
rm -f "$ROOT.log"
# The image's apt: the same mirror, with updates and (where apt has it) security.
{
  echo "deb $MIRROR $SUITE main"
  echo "deb $MIRROR $SUITE-updates main"
  [ -z "$SECURITY" ] || echo "deb $SECURITY $SUITE-security main"
} > "$ROOT/etc/apt/sources.list"
rm -rf "$ROOT"/var/cache/apt/archives/*.deb "$ROOT"/var/lib/apt/lists/* "$ROOT"/var/log/*.log
tar --numeric-owner -C "$ROOT" -c . | podman import --quiet --change 'CMD ["/bin/bash"]' \
  --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' - "${TAGS[0]}" > /dev/null
podman tag "${TAGS[0]}" "${TAGS[1]}"
echo "container-base: ${TAGS[*]} made in $(($(date +%s) - start)) s," \
  "$(podman image inspect --format '{{.Size}}' "${TAGS[0]}") bytes"
