#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, clang, build-fuzz/) and runs each for a fixed time,
# starting from and adding to its corpus in tests/fuzz/<harness>/ (kept small: only inputs that
# reach new code are merged back). A crash leaves its input in build-fuzz/crashes/<harness>/ and
# makes the script fail; every such input becomes a regression test.
# Usage: scripts/fuzz.sh [seconds-per-harness] [harness...]   (default 60 s, every harness)
#   e.g. scripts/fuzz.sh 600 image_loader mot_reader
#   CAMRULER_FUZZ_ARGS adds libFuzzer flags, e.g. "-fork=1 -ignore_crashes=1" to go on past a
#   known crash (each is still saved in build-fuzz/crashes/).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
all=(image_loader mot_reader stereo_calibration plane_calibration yolo_graph tracker_config
     reference_spec server)
[ $# -gt 0 ] && harnesses=("$@") || harnesses=("${all[@]}")
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCAMRULER_FUZZ=ON -DCAMRULER_BUILD_TESTS=OFF -DCAMRULER_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target "${harnesses[@]/#/fuzz_}"
status=0
for h in "${harnesses[@]}"; do
  corpus=tests/fuzz/$h work=build-fuzz/corpus/$h crashes=build-fuzz/crashes/$h/
  mkdir -p "$corpus" "$work" "$crashes"
  max_len=4096
  case $h in image_loader | yolo_graph) max_len=65536 ;; server) max_len=16384 ;; esac
  # A harness's dictionary (fuzz/<harness>.dict: the tokens of its format) where it has one.
  dict=()
  [ -f fuzz/"$h".dict ] && dict=(-dict=fuzz/"$h".dict)
  echo "== $h: ${seconds} s" >&2
  # shellcheck disable=SC2086 # the extra flags are meant to split
  if ! build-fuzz/fuzz/fuzz_"$h" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$crashes" "${dict[@]}" \
      ${CAMRULER_FUZZ_ARGS:-} \
      "$work" "$corpus" \
      2>build-fuzz/fuzz-"$h".log; then
    echo "$h: FAILED, see build-fuzz/fuzz-$h.log and $crashes" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" build-fuzz/fuzz-"$h".log >&2 || true
  # Keep only the inputs that add coverage.
  merged=build-fuzz/merged/$h
  rm -rf "$merged" && mkdir -p "$merged"
  build-fuzz/fuzz/fuzz_"$h" -merge=1 -max_len="$max_len" "$merged" "$corpus" "$work" \
    2>>build-fuzz/fuzz-"$h".log
  rm -rf "$corpus" && mv "$merged" "$corpus"
done
exit $status
