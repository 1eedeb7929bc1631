#!/usr/bin/env bash
# The demo: bakes the irradiance of real environment maps and renders a real mesh under each.
# Uses only files that Debian packages install (blender-data, assimp-testmodels).
# Usage: run_demo.sh BUILD_DIR OUT_DIR
set -euo pipefail
build=$1
out=$2
bake="$build/bake/cli/penumbra-bake"
render="$build/tools/render/penumbra-render"
worlds=/usr/share/blender/datafiles/studiolights/world
models=/usr/share/assimp/models
mkdir -p "$out/irradiance" "$out/render"

maps=(courtyard forest sunset interior)
mesh="$models/PLY/Wuson.ply"

echo "== Irradiance (9 SH coefficients, Ramamoorthi & Hanrahan 2001) =="
for m in "${maps[@]}"; do
  "$bake" irradiance "$worlds/$m.exr" --window auto -o "$out/irradiance/$m.json"
  echo "  $out/irradiance/$m.json"
done

echo "== Renders: $(basename "$mesh") under each map (per-fragment SH irradiance) =="
for m in "${maps[@]}"; do
  "$render" --mesh "$mesh" --env "$worlds/$m.exr" --window auto --shading fragment \
    -o "$out/render/wuson_$m.png"
  echo "  $out/render/wuson_$m.png"
done
