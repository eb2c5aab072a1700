#!/bin/sh
# Installs the Debian 12 packages rlnav needs, if any are missing (README.md#quick-start).
set -eu
PKGS="cmake make g++ pkg-config git libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
libgtest-dev libgmock-dev libbenchmark-dev libbullet-dev liburdfdom-dev libassimp-dev libosmesa6-dev \
libpng-dev ffmpeg python3 python3-matplotlib pybind11-dev python3-dev python3-numpy python3-pytest \
clang libclang-rt-14-dev lld libonnx-dev libprotobuf-dev"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
# Node.js for the test suite's readers of our output (ONNX Runtime): Debian's, unless the commands
# are there already (another nodejs that carries its own npm conflicts with Debian's npm package).
command -v node >/dev/null 2>&1 || missing="$missing nodejs"
command -v npm >/dev/null 2>&1 || missing="$missing npm"
if [ -n "$missing" ]; then
  echo "install-deps: installing:$missing" >&2
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
fi
# The npm packages, at the versions tools/node/package-lock.json pins (no install scripts: ONNX
# Runtime's CPU library is in its package; its script fetches GPU builds from elsewhere). Without
# the registry the tests that need them skip, naming this file; with it, a failed install fails here.
node_dir="$(cd "$(dirname "$0")" && pwd)/node"
if ! cmp -s "$node_dir/package-lock.json" "$node_dir/node_modules/.rlnav-lock" 2>/dev/null; then
  if (cd "$node_dir" && npm ping >/dev/null 2>&1); then
    (cd "$node_dir" && npm ci --ignore-scripts --no-audit --no-fund)
    cp "$node_dir/package-lock.json" "$node_dir/node_modules/.rlnav-lock"
    rm -f "$node_dir/.registry-unreachable"
  else
    echo "the npm registry could not be reached when tools/install-deps.sh ran ($(date -u +%FT%TZ))" > "$node_dir/.registry-unreachable"
    echo "install-deps: the npm registry cannot be reached; tests that need its packages will skip" >&2
  fi
fi
