#!/usr/bin/env bash
# Installs every build and test dependency from Debian 12's packages.
# Idempotent: prints nothing and installs nothing when all packages are present.
set -euo pipefail
pkgs=(cmake g++ make libeigen3-dev libspectra-dev libprotobuf-dev protobuf-compiler libgtest-dev libgmock-dev
      libbenchmark-dev libfastrtps-dev fastddsgen fastdds-tools gnuplot-nox
      iproute2 nftables debootstrap procps nlohmann-json3-dev jq python3-jsonschema libcli11-dev libspdlog-dev libfmt-dev python3-venv zlib1g-dev libssl-dev openssl
      clang-14 libclang-rt-14-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
