#!/usr/bin/env bash
# Small files that claim huge images (issue 17's first two rows and their variants): each must get
# one clear sentence and exit code 3 from `camruler measure` within 1 s and under 200 MB RSS.
# The files come from the generators the tests use (tests/io/hostile_images.h): the io test program
# writes them while it checks the exit codes, so this script and the test cannot drift apart.
# Usage: bench/hostile_inputs.sh [build-dir]   (default: build; needs camruler and camruler_io_tests)
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "${1:-build}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && "$build/tests/camruler_io_tests" --gtest_filter='HostileImagesCli.*' >/dev/null)
failed=0
printf '%-18s %9s %8s %6s  %s\n' file bytes wall_s rss_mb "exit: message"
for f in "$work"/hostile_images_tmp/*; do
  set +e
  /usr/bin/time -v -o "$work/time.txt" "$build/camruler" measure "$f" >/dev/null 2>"$work/err.txt"
  code=$?
  set -e
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,t,":"); s=0; for(i=1;i<=n;i++) s=s*60+t[i]; print s}' "$work/time.txt")
  rss=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2/1024}' "$work/time.txt")
  printf '%-18s %9d %8.2f %6d  %d: %s\n' "$(basename "$f")" "$(stat -c %s "$f")" "$wall" "$rss" "$code" \
    "$(head -c 160 "$work/err.txt" | tr -d '\n')"
  if [ "$code" -ne 3 ] || awk -v w="$wall" -v r="$rss" 'BEGIN {exit !(w >= 1 || r >= 200)}'; then
    failed=1
  fi
done
[ "$failed" -eq 0 ] && echo "all refused within 1 s and 200 MB" || { echo "FAILED: see above"; exit 1; }
