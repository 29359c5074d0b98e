#!/usr/bin/env bash
# Installs what camruler needs on a fresh Debian 12 machine (as root) and builds it.
# Usage: scripts/setup.sh [build-dir]   (default: build; CAMRULER_CMAKE_ARGS adds configure options)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}
PKGS=(build-essential cmake pkg-config ccache
      libopencv-dev nlohmann-json3-dev libcli11-dev libcpp-httplib-dev
      libgtest-dev libgmock-dev libbenchmark-dev libexif-dev
      libjpeg62-turbo-dev libpng-dev libwebp-dev libtiff-dev clang
      libonnx-dev libprotobuf-dev protobuf-compiler libyaml-cpp-dev python3-opencv chromium nodejs)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "camruler setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "camruler setup: run as root (or with sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || true
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
JOBS=$(nproc)
# shellcheck disable=SC2086 # the extra arguments are meant to split
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${CAMRULER_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
