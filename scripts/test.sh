#!/usr/bin/env bash
# Set up, build and run the whole test suite (unit, pipeline and, where ../shared exists, real-data tests).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
scripts/web-test-setup.sh
cd build && ctest --output-on-failure -j "$(nproc)"
