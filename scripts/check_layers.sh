#!/usr/bin/env bash
# The layer check: every `#include "camruler/<layer>/..."` in a layer's sources, a test program's
# or an app's must name a layer that the build declares it depends on (directly or through the
# layers it declares), and the declared layers must not depend on each other in a circle. The
# build writes what it declares (camruler_module(NAME DEPS ...) in src/camruler/NAME/CMakeLists.txt,
# camruler_test_layers in tests/CMakeLists.txt) to <build>/camruler_layers.txt, one line each:
#   <folder> <layer or -> <declared layer>...
# Usage: scripts/check_layers.sh <build>/camruler_layers.txt [source-dir]   (ctest runs it)
set -euo pipefail
layers_file=${1:?usage: scripts/check_layers.sh <build>/camruler_layers.txt [source-dir]}
src_dir=${2:-$(cd "$(dirname "$0")/.." && pwd)}
# A check that read no declarations would pass everything: refuse a missing or empty file.
if [ ! -f "$layers_file" ] || [ ! -s "$layers_file" ]; then
  echo "layer check: $layers_file is not the build's declarations file (<build>/camruler_layers.txt)" >&2
  exit 2
fi

declare -A deps_of=()   # layer -> its declared layers
declare -a units=()     # "folder|layer|declared..."
while read -r folder layer declared; do
  [ -z "$folder" ] && continue
  units+=("$folder|$layer|$declared")
  [ "$layer" != "-" ] && deps_of[$layer]="$declared"
done <"$layers_file"

# Everything reachable from the given layers through the declared dependencies.
closure() {
  local -A seen=()
  local -a todo=($@)
  while [ ${#todo[@]} -gt 0 ]; do
    local l=${todo[0]}
    todo=("${todo[@]:1}")
    [ -n "${seen[$l]:-}" ] && continue
    seen[$l]=1
    todo+=(${deps_of[$l]:-})
  done
  echo "${!seen[@]}"
}

status=0
for layer in "${!deps_of[@]}"; do
  for reached in $(closure ${deps_of[$layer]}); do
    if [ "$reached" = "$layer" ]; then
      echo "layer check: $layer depends on itself through its declared layers (${deps_of[$layer]}): dependencies must point one way" >&2
      status=1
    fi
  done
done

for unit in "${units[@]}"; do
  IFS='|' read -r folder layer declared <<<"$unit"
  allowed=" $(closure $declared) $layer "
  while IFS=: read -r file line text; do
    included=$(sed -E 's|.*#[[:space:]]*include[[:space:]]*"camruler/([a-z_0-9]+)/.*|\1|' <<<"$text")
    case "$allowed" in *" $included "*) continue ;; esac
    where=${layer/#-/$folder}
    echo "layer check: ${file#"$src_dir"/}:$line includes camruler/$included/ but $where does not declare $included (declared: ${declared:-none}); declare it in its CMakeLists.txt if the dependency is meant, or move the code" >&2
    status=1
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"camruler/' "$src_dir/$folder" \
             --include='*.h' --include='*.cpp' --include='*.hpp' || true)
done
if [ $status -eq 0 ]; then
  echo "layer check: ${#units[@]} folders include only the layers they declare"
fi
exit $status
