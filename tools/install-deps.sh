#!/bin/sh
# Installs the Debian 12 packages rlnav needs, if any are missing (README.md#quick-start).
set -eu
PKGS="cmake make g++ pkg-config git libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
libgtest-dev libgmock-dev libbenchmark-dev libbullet-dev liburdfdom-dev libassimp-dev libosmesa6-dev \
libpng-dev ffmpeg python3 python3-matplotlib pybind11-dev python3-dev python3-numpy python3-pytest \
clang libclang-rt-14-dev lld"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "install-deps: installing:$missing" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
