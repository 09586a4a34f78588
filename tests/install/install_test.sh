#!/usr/bin/env bash
# The installed package as a user gets it: `cmake --install` into a temporary prefix, which is
# then moved (nothing may point at where it was installed, nor at the source or build tree);
# the example consumers (examples/map_sequence and examples/closed_loop, each its own CMake
# project) are built against the moved prefix with find_package(semex) and run, and the installed `semex render` and
# `semex run` run from a directory without a config/, finding their config and model beside
# the binary. Also checks that no source or build path is in any installed file.
#   install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir="$(cd "$1" && pwd)"
source_dir="$(cd "$2" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
step() { echo "== [${SECONDS} s] $*"; }

step "install into $work/staging"
cmake --install "$build_dir" --prefix "$work/staging" > "$work/install.log"
mv "$work/staging" "$work/prefix"
prefix="$work/prefix"

step "no source or build path in the installed files"
# (A path as short as /src could match bytes of any binary: such a path is not looked for.)
patterns=()
for d in "$source_dir" "$build_dir"; do
  if [ "${#d}" -ge 8 ]; then patterns+=(-e "$d"); else echo "install_test: $d too short to look for"; fi
done
if [ "${#patterns[@]}" -gt 0 ] && grep -rlF "${patterns[@]}" "$prefix"; then
  echo "install_test: the files above name the source or build tree" >&2
  exit 1
fi
for f in bin/semex lib/cmake/semex/semexConfig.cmake lib/cmake/semex/semexConfigVersion.cmake \
         share/semex/config/default.yaml share/semex/models/bisenet_shipyard.onnx \
         include/semex/core/frame.hpp include/semex/pipeline/staged_pipeline.hpp; do
  [ -e "$prefix/$f" ] || { echo "install_test: $f not installed" >&2; exit 1; }
done

for example in map_sequence closed_loop; do
  step "build examples/$example against the prefix"
  cp -r "$source_dir/examples/$example" "$work/$example"
  cmake -S "$work/$example" -B "$work/$example-build" -DCMAKE_PREFIX_PATH="$prefix" \
    > "$work/$example.log"
  cmake --build "$work/$example-build" -j2 >> "$work/$example.log" || { cat "$work/$example.log"; exit 1; }
done

# Nothing of the source tree is reachable from here: no config/ in the working directory.
mkdir "$work/elsewhere"
cd "$work/elsewhere"

step "run the example"
"$work/map_sequence-build/map_sequence" --frames 8 --out out | tee "$work/example_run.log"
grep -q "captured 8 fused 8" "$work/example_run.log"
[ -s out/map.ot ]

step "run the closed-loop example (its own vehicle and camera)"
"$work/closed_loop-build/closed_loop" --iterations 3 --out loop | tee "$work/loop_run.log"
grep -qE "^termination (iterations|complete) iterations 3 " "$work/loop_run.log"
[ -s loop/map.ot ]

step "installed semex render"
"$prefix/bin/semex" render --out render > "$work/render.log" 2>&1 || { cat "$work/render.log"; exit 1; }
[ -s render/rgb.png ] && [ -s render/labels.png ]

step "installed semex run --iterations 5 (the shipped network)"
"$prefix/bin/semex" --set camera.width=128 --set camera.height=72 run --iterations 5 --out run \
  > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
grep -q '"iterations": 5' run/summary.json || { cat run/summary.json; exit 1; }

step "--config overrides the installed default"
cp -r "$prefix/share/semex/config" "$work/my_config"
sed -i 's/^  backend: onnx/  backend: no_such_backend/' "$work/my_config/segmentation.yaml"
if "$prefix/bin/semex" --config "$work/my_config/default.yaml" render --out render2 \
     > "$work/override.log" 2>&1; then
  echo "install_test: --config was not read" >&2
  exit 1
fi
grep -q "no_such_backend" "$work/override.log" || { cat "$work/override.log"; exit 1; }
step "done"
