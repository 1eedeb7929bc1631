#!/usr/bin/env bash
# The demo: every feature of Penumbra on real assets that Debian packages install
# (blender-data's CC0 HDR worlds, assimp-testmodels' meshes). Nothing outside the repository and
# those packages is read. Usage: run_demo.sh BUILD_DIR OUT_DIR
set -euo pipefail
build=$1
out=$2
bake="$build/bake/cli/penumbra-bake"
render="$build/tools/render/penumbra-render"
worlds=/usr/share/blender/datafiles/studiolights/world
models=/usr/share/assimp/models
for f in "$worlds/courtyard.exr" "$models/PLY/Wuson.ply" "$models/glTF2/draco/2CylinderEngine.gltf"; do
  [ -f "$f" ] || { echo "demo: missing $f (install blender-data and assimp-testmodels)" >&2; exit 2; }
done
rm -rf "$out"
mkdir -p "$out/irradiance" "$out/render" "$out/prt"

maps=(courtyard forest sunset interior)
mesh="$models/PLY/Wuson.ply"
engine="$models/glTF2/draco/2CylinderEngine.gltf"

echo "== 1. Irradiance: 9 SH coefficients per map (Ramamoorthi & Hanrahan 2001) =="
for m in "${maps[@]}"; do
  "$bake" irradiance "$worlds/$m.exr" --window auto -o "$out/irradiance/$m.json"
  echo "  $out/irradiance/$m.json"
done

echo "== 2. A real mesh ($(basename "$mesh")) under each map, per-fragment SH irradiance =="
for m in "${maps[@]}"; do
  "$render" --mesh "$mesh" --env "$worlds/$m.exr" --window auto --shading fragment --exposure -0.5 \
    -o "$out/render/wuson_$m.png" >/dev/null
  echo "  $out/render/wuson_$m.png"
done

echo "== 3. SH PRT (Sloan, Kautz & Snyder 2002) of the 2CylinderEngine glTF-Draco scene =="
"$bake" prt "$engine" --mode shadowed --order 4 --rays 256 --quiet \
  -o "$out/prt/engine_shadowed.pnb" --report "$out/prt/engine_shadowed.report.json"
echo "  $out/prt/engine_shadowed.pnb (report: $out/prt/engine_shadowed.report.json)"
"$bake" prt "$engine" --mode interreflected --bounces 2 --order 4 --rays 256 --quiet \
  -o "$out/prt/engine_interreflected.pnb" --report "$out/prt/engine_interreflected.report.json"
echo "  $out/prt/engine_interreflected.pnb (report: $out/prt/engine_interreflected.report.json)"
for mode in shadowed interreflected; do
  for m in courtyard sunset interior; do
    "$render" --pack "$out/prt/engine_$mode.pnb" --env "$worlds/$m.exr" --exposure -0.5 \
      -o "$out/prt/engine_${mode}_$m.png" >/dev/null
    echo "  $out/prt/engine_${mode}_$m.png"
  done
done

echo "== 4. Scene: bake only what samples/scenes/demo.json declares, and say what was skipped =="
scene_dir="$out/scene"
"$bake" scene "$(dirname "$0")/../../samples/scenes/demo.json" -o "$scene_dir" --quiet
python3 - "$scene_dir/scene_report.json" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
for obj in report.get("objects", []):
    done = []
    for c in obj.get("computed", []):
        text = f"{c['effect']} ({c.get('mode', c.get('status'))}, {c.get('rays_cast', 0):,} rays)"
        if "instance_of" in c:
            text += f" shared with {c['instance_of']}"
        done.append(text)
    print(f"  {obj['name']}: computed " + "; ".join(done))
    for s in obj.get("skipped", []):
        print(f"      skipped {s['what']}: {s['why']}")
PY
echo "  $scene_dir/scene_report.json"
echo "  Path each object takes under each map (runtime PathChooser, 5% budget, after hysteresis settles):"
"$build/tools/scene_paths/penumbra-scene-paths" "$scene_dir" | sed 's/^/  /'

echo "  The scene drawn through the scene layer (what a game draws: samples/game_loop), sunrise map:"
"$build/samples/game_loop/game_loop_headless" "$scene_dir" "$out/scene_sunrise.png" \
  --environment sunrise --width 640 --height 480 --frames 20 | sed -n '1,5p' | sed 's/^/  /'
echo "  $out/scene_sunrise.png"

echo "== 5. All-frequency wavelets (Ng, Ramamoorthi & Hanrahan 2003) vs SH on a hero standing on a receiver under a small sun =="
# Blender's sunrise world: a sun of 32,744:1 holding 61% of the energy in 0.1% of the texels. Both
# the hero and its floor carry SH order 6 and 6x32x32 wavelet transport; the same scene is drawn
# once on SH everywhere (--path sh) and once on wavelets (--path baked), through the scene layer.
hero_dir="$out/hero"
"$bake" scene "$(dirname "$0")/../../samples/scenes/hero_on_floor.json" -o "$hero_dir/scene" --quiet
cam="eye=0.5,4.5,5.5;target=0,0.3,0;fov=40"
for p in sh baked; do
  "$render" --scene "$hero_dir/scene" --path "$p" --camera "$cam" --exposure -2 --width 640 \
    --height 480 -o "$hero_dir/$p.png" >/dev/null
done
/usr/bin/python3 - "$hero_dir/sh.png" "$hero_dir/baked.png" "$hero_dir/sh_vs_wavelet.png" <<'PY'
import sys
from PIL import Image, ImageDraw
left, right = Image.open(sys.argv[1]).convert("RGB"), Image.open(sys.argv[2]).convert("RGB")
both = Image.new("RGB", (left.width + right.width, left.height))
both.paste(left, (0, 0))
both.paste(right, (left.width, 0))
draw = ImageDraw.Draw(both)
for x, text in ((10, "SH order 6, shadowed PRT: the sun's shadows blur away"),
                (left.width + 10, "Haar wavelets 6x32x32, 200 terms: sharp sun shadows")):
    draw.rectangle((x - 4, 6, x + 7 * len(text) + 4, 24), fill=(0, 0, 0))
    draw.text((x, 9), text, fill=(255, 255, 255))
both.save(sys.argv[3])
PY
echo "  $hero_dir/sh_vs_wavelet.png (left: SH everywhere; right: wavelets; same scene, map and camera)"

echo "== 6. What accuracy costs in time: penumbra-bench accuracy --quick =="
"$build/tools/bench/penumbra-bench" accuracy --quick --out "$out/accuracy" >/dev/null
echo "  knob / map / mesh: knee of the error-against-time curve; cheapest setting within 5%"
grep -E '^- .*(knee|cheapest)' "$out/accuracy/summary.md" | sed 's/^- /  /; s/\*\*//g'
echo "  plots: $out/accuracy/*.png, summary: $out/accuracy/summary.md"
