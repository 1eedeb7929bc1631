#!/usr/bin/env bash
# The figures of docs/REFLECTANCE_FIELDS.md.
#
# 1. Box against Gaussian bases under a small moving light (2D): reflectance_field_test's sweep
#    with PENUMBRA_FIGURE_DIR set writes the per-frame totals and errors (reflectance_aliasing.csv)
#    and the middle frame's direct, box and Gaussian images; plot_reflectance_aliasing.py draws
#    the totals against the light's azimuth (reflectance_aliasing.png).
# 2. 4D incident light fields: the teapot on a floor under an 8×8 ceiling 6 above it, captured
#    as a 4D field (8×8 light-plane cells × 24 direction patches: 1,536 basis images of 128×96),
#    imported, and relit by penumbra-render under a uniform sky through the open ceiling, a
#    ceiling with its left half blocked (the right half twice as bright), and a window (frame and
#    cross mullions). A 2D field cannot tell these apart: all three are the same distant light.
#
#   tools/demo/reflectance_figures.sh BUILD_DIR OUT_DIR      e.g. build/release docs/reflectance
set -euo pipefail
build=$(cd "$1" && pwd)
mkdir -p "$2"
out=$(cd "$2" && pwd)
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
data="${DATA_DIR:-$root/../shared/data}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

PENUMBRA_FIGURE_DIR="$out" "$build/tests/reflectance_field_test" \
  --gtest_filter='ReflectanceField.BoxBasesAlias*'
# Debian's python3-matplotlib lives under /usr/bin/python3 whatever python3 the PATH finds.
python=python3
[ -x /usr/bin/python3 ] && python=/usr/bin/python3
"$python" "$root/tools/demo/plot_reflectance_aliasing.py" "$out/reflectance_aliasing.csv" \
  "$out/reflectance_aliasing.png"

# The teapot and a 14×14 floor of 8×8 quads (normal +Y), as one OBJ.
mesh="$work/teapot_floor.obj"
grep -E '^(v|f) ' "$data/meshes/teapot.obj" >"$mesh"
nv=$(grep -c '^v ' "$data/meshes/teapot.obj")
awk -v nv="$nv" 'BEGIN {
  n = 8
  for (j = 0; j <= n; j++) for (i = 0; i <= n; i++) printf "v %g 0 %g\n", -7 + 14 * i / n, -7 + 14 * j / n
  for (j = 0; j < n; j++) for (i = 0; i < n; i++) {
    a = nv + 1 + j * (n + 1) + i; b = a + 1; c = a + n + 1; d = c + 1
    printf "f %d %d %d\nf %d %d %d\n", a, c, b, b, c, d
  }
}' >>"$mesh"

# Flat Radiance (RGBE) images: rgbe 128 128 128 129 is 1.0, 130 is 2.0, all zero is black.
radiance() {  # $1 file, $2 width, $3 height, $4 awk expression of x, y giving 0, 1 or 2
  {
    printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n' "$3" "$2"
    awk -v w="$2" -v h="$3" 'BEGIN {
      for (y = 0; y < h; y++) for (x = 0; x < w; x++) {
        v = '"$4"'
        if (v == 0) printf "%c%c%c%c", 0, 0, 0, 0
        else printf "%c%c%c%c", 128, 128, 128, (v == 2 ? 130 : 129)
      }
    }'
  } >"$1"
}
export LC_ALL=C  # awk's %c writes bytes
radiance "$work/sky.hdr" 16 8 '1'
radiance "$work/half.hdr" 64 64 '(x < 32 ? 0 : 2)'
radiance "$work/window.hdr" 64 64 \
  '((x - 31.5 < 5 && 31.5 - x < 5) || (y - 31.5 < 5 && 31.5 - y < 5) || x < 4 || y < 4 || x >= 60 || y >= 60) ? 0 : 1'

mkdir "$work/field"
"$build/bake/cli/penumbra-bake" reflectance-field capture "$mesh" \
  --view 'eye=0,8,11;target=0,0.5,0;fov=45;size=128x96' --cube 8 --grid 2 --fine-cube 16 \
  --rays 2 --cells 8 --fine-cells 16 --plane 'origin=-4,6,-4;u=8,0,0;v=0,0,8' -o "$work/field"
"$build/bake/cli/penumbra-bake" reflectance-field import "$work/field" -o "$work/field.pnb"
for p in open half window; do
  pattern=()
  [ "$p" = open ] || pattern=(--pattern "$work/$p.hdr")
  "$build/tools/render/penumbra-render" --pack "$work/field.pnb" --env "$work/sky.hdr" \
    "${pattern[@]}" --exposure 1 -o "$out/light_field_$p.png"
done
