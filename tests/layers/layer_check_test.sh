#!/usr/bin/env bash
# tools/check_layers passes on this tree, and fails, naming the file and the layers, on a copy
# of it with an upward include added: a core header that includes mapping, and the runtime
# (the stage threads, which must run without the simulator) including the renderer.
#   layer_check_test.sh SOURCE_DIR
set -euo pipefail
src="$(cd "$1" && pwd)"
"$src/tools/check_layers" "$src"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
check_caught() {  # FILE HEADER EXPECTED
  rm -rf "$work/tree"
  mkdir "$work/tree"
  cp -r "$src/include" "$src/src" "$src/pipeline" "$src/profiling" "$work/tree/"
  echo "#include \"$2\"" >> "$work/tree/$1"
  if "$src/tools/check_layers" "$work/tree" > "$work/out.txt"; then
    echo "layer_check_test: $1 including $2 was not caught" >&2
    exit 1
  fi
  cat "$work/out.txt"
  grep -q "^$1:[0-9]*: $3 ($2)$" "$work/out.txt" || { echo "layer_check_test: wrong report" >&2; exit 1; }
  [ "$(wc -l < "$work/out.txt")" -eq 1 ] || { echo "layer_check_test: more than one report" >&2; exit 1; }
}
check_caught include/semex/core/frame.hpp semex/mapping/semantic_octree.hpp "core includes mapping"
check_caught pipeline/staged_pipeline.cpp semex/sim/renderer.hpp "runtime includes sim"
check_caught profiling/bench_map.cpp pipeline/app/cli_app.hpp "bench includes cli"
echo "layer_check_test: each upward include was caught"
