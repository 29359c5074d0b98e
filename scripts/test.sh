#!/usr/bin/env bash
# Set up, build and run the whole test suite (unit, pipeline and, where ../shared exists, real-data tests).
# Usage: scripts/test.sh              the Release build in build/
#        scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/;
#                                     any report fails the test that caused it
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=build
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-asan
  # Debug info for readable reports; benchmarks are not part of the suite.
  export CAMRULER_CMAKE_ARGS="-DCAMRULER_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAMRULER_BUILD_BENCHMARKS=OFF"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  # LeakSanitizer covers the OpenCV media plugin too: it is loaded once and never closed, so its
  # frames stay symbolised. OpenCV's gPhoto2 video backend, which VideoCapture tries on a file no
  # other backend opens, enumerates USB cameras through libgphoto2 and libusb and never frees the
  # list (a system library's leak, not ours); camruler never reads cameras over gPhoto2, so the
  # backend is switched off for the run instead of suppressing leaks by name.
  export OPENCV_VIDEOIO_PRIORITY_GPHOTO2=0
elif [ $# -gt 0 ]; then
  echo "usage: scripts/test.sh [--sanitize]" >&2
  exit 2
fi
scripts/setup.sh "$build_dir"
scripts/web-test-setup.sh
cd "$build_dir" && ctest --output-on-failure -j "$(nproc)"
