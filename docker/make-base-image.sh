#!/usr/bin/env bash
# Builds the Debian 12 base image locally, for machines with no image registry:
# debootstrap (minbase) from the Debian mirror this machine's apt already uses,
# read from its configuration, imported and tagged debian:bookworm so that the
# Dockerfile's ordinary FROM line resolves. Does nothing if the tag exists.
# On a machine that reaches a registry, skip this: `docker build` pulls the image.
# Usage: docker/make-base-image.sh [TAG]    (default debian:bookworm; needs root)
set -euo pipefail
tag=${1:-debian:bookworm}
if docker image inspect "$tag" >/dev/null 2>&1; then
  echo "base image $tag exists"
  exit 0
fi
mirror=""
# deb822 sources (Debian 12 default) first, then the one-line format.
for f in /etc/apt/sources.list.d/*.sources; do
  [ -f "$f" ] || continue
  mirror=$(awk '/^URIs:/ { for (i = 2; i <= NF; i++) if ($i !~ /security/) { print $i; exit } }' "$f")
  [ -n "$mirror" ] && break
done
if [ -z "$mirror" ] && [ -f /etc/apt/sources.list ]; then
  mirror=$(awk '$1 == "deb" && $0 !~ /security/ { for (i = 2; i <= NF; i++) if ($i ~ /^(http|https|file):/) { print $i; exit } }' /etc/apt/sources.list)
fi
[ -n "$mirror" ] || { echo "make-base-image: no Debian mirror found in /etc/apt/sources.list{,.d}" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "make-base-image: debootstrap is missing (apt-get install debootstrap)" >&2; exit 1; }
root=$(mktemp -d /tmp/swarm-rootfs.XXXXXX)
trap 'rm -rf "$root"' EXIT
echo "make-base-image: debootstrap bookworm from the configured mirror into $root"
debootstrap --variant=minbase bookworm "$root" "$mirror" > "$root.log" 2>&1 || { tail -n 20 "$root.log" >&2; exit 1; }
rm -f "$root.log"
rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/*
tar -C "$root" -c . | docker import --change 'CMD ["/bin/bash"]' - "$tag" >/dev/null
echo "make-base-image: tagged $tag"
