#!/usr/bin/env bash
# The embedding checks of docs/EMBEDDING.md, as CI runs them after `./build.sh test`:
#  1. `cmake --install` of the Release build into a temporary prefix, then samples/ built on its
#     own against that prefix alone (find_package(Penumbra)) and its headless game loop run on a
#     scene baked by the Release build's penumbra-bake;
#  2. the runtime alone (-DPENUMBRA_RUNTIME_ONLY=ON) built with -fno-exceptions, whose link lines
#     and binaries must hold none of the bake dependencies, installed and used the same way.
# Usage: tools/ci/check_package.sh RELEASE_BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
release=$(cd "$1" && pwd)
jobs=$(nproc 2>/dev/null || echo 2)
work=$(mktemp -d "${TMPDIR:-/tmp}/penumbra-package.XXXXXX")
trap 'rm -rf "$work"' EXIT
export EGL_PLATFORM=surfaceless

echo "check_package: baking the demo scene with $release's penumbra-bake" >&2
"$release/bake/cli/penumbra-bake" scene "$root/samples/scenes/demo.json" -o "$work/scene" --quiet

run_samples() {  # $1 = prefix, $2 = build dir
  cmake -S "$root/samples" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$1" >/dev/null
  cmake --build "$2" -j "$jobs" >/dev/null
  "$2/game_loop/game_loop_headless" "$work/scene" "$2/frame.png" --environment sunrise --frames 10 \
    >"$2/run.txt"
  head -n 3 "$2/run.txt"
}

echo "check_package: 1. install the Release build, build samples/ against it" >&2
cmake --install "$release" --prefix "$work/full" >/dev/null
test -f "$work/full/lib/cmake/Penumbra/PenumbraConfig.cmake"
test -x "$work/full/bin/penumbra-bake"
test -f "$work/full/include/penumbra/scene/scene.h"
test -f "$work/full/include/penumbra/gl/prt_transfer.glsl"
run_samples "$work/full" "$work/samples-full"

echo "check_package: 2. the runtime alone with -fno-exceptions" >&2
cmake -S "$root" -B "$work/runtime" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DPENUMBRA_RUNTIME_ONLY=ON -DCMAKE_CXX_FLAGS=-fno-exceptions >/dev/null
cmake --build "$work/runtime" -j "$jobs" >/dev/null
bake_deps='tbb|OpenEXR|Imath|embree|draco|OpenMesh|nlohmann|libz\.|CLI11|tinygltf|glfw3?\.a'
links=$(cd "$work/runtime" && ninja -t commands samples/game_loop/game_loop_headless | tail -n 1)
if grep -Eq "$bake_deps" <<<"$links"; then
  echo "check_package: the runtime-only link line holds a bake dependency:" >&2
  echo "$links" >&2
  exit 1
fi
if ldd "$work/runtime/samples/game_loop/game_loop_headless" | grep -Eq "$bake_deps"; then
  echo "check_package: the runtime-only sample loads a bake dependency:" >&2
  ldd "$work/runtime/samples/game_loop/game_loop_headless" >&2
  exit 1
fi
cmake --install "$work/runtime" --prefix "$work/runtime-prefix" >/dev/null
if ls "$work/runtime-prefix/lib" | grep -Eq 'penumbra_(import|transfer|plan|env)'; then
  echo "check_package: the runtime-only install holds bake libraries" >&2
  exit 1
fi
run_samples "$work/runtime-prefix" "$work/samples-runtime"
echo "check_package: ok (install + standalone samples; runtime-only, -fno-exceptions, no bake dependency)"
