#!/usr/bin/env bash
# The validation table of docs/INVERSE_LIGHTING.md: photos of the Utah teapot under the royal
# esplanade map rendered by penumbra-render (SH PRT packs of each order, convex = unshadowed
# transfer, shadowed = self-shadowing transfer), the lighting recovered by penumbra-bake
# inverse-lighting with added Gaussian noise and reduced mask coverage, and the error against the
# map's own SH (--truth) as a Markdown table on stdout.
# Usage: tools/inverse/validation_table.sh BUILD_DIR DATA_DIR [WORK_DIR]
set -euo pipefail
build=$(cd "$1" && pwd)
data=$(cd "$2" && pwd)
work=${3:-$(mktemp -d "${TMPDIR:-/tmp}/penumbra-inverse.XXXXXX")}
mkdir -p "$work"
bake="$build/bake/cli/penumbra-bake"
render="$build/tools/render/penumbra-render"
mesh="$data/meshes/teapot.obj"
map="$data/envmaps/royal_esplanade_1k.hdr"
camera='eye=0.2,3.5,9;target=0.2,1.5,0;fov=45'
export EGL_PLATFORM=${EGL_PLATFORM:-surfaceless}

row() {  # order transfer noise keep report
  python3 - "$@" <<'PY'
import json, sys
order, transfer, noise, keep, path = sys.argv[1:]
r = json.load(open(path))
t = r["truth"]
bands = t["relative_error_per_band"]
low = bands[:3]
c = r["channels"][0]
cond = c["condition_number"]
print(f"| {order} | {transfer} | {float(noise)*100:g}% | {float(keep)*100:g}% | "
      f"{r['pixels']['used']} | {t['relative_error']:.2e} | {max(low):.2e} | "
      f"{c['lambda']:.2e} | {c['effective_parameters']:.1f} | "
      f"{'rank-deficient' if cond is None else f'{cond:.2e}'} |")
PY
}

echo "| order | transfer | noise | coverage | pixels | rel. L2 error, all bands | worst band l<=2 | lambda (GCV) | eff. params | cond(A), red |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for transfer in unshadowed shadowed; do
  for order in 2 3 4 6; do
    pack="$work/teapot_${transfer}_$order.pnb"
    photo="$work/photo_${transfer}_$order.exr"
    "$bake" prt "$mesh" --mode "$transfer" --order "$order" --quiet -o "$pack"
    "$render" --pack "$pack" --env "$map" --window none --background grey --camera "$camera" \
      --width 160 --height 120 --exr "$photo" >/dev/null
    for case in "0 1" "0.001 1" "0.01 1" "0.1 1" "0.01 0.5" "0.01 0.25"; do
      set -- $case
      report="$work/report_${transfer}_${order}_$1_$2.json"
      "$bake" inverse-lighting "$mesh" --photo "$photo" --camera "$camera" --transfer "$transfer" \
        --order "$order" --add-noise "$1" --keep-fraction "$2" --truth "$map" --quiet \
        --report "$report"
      row "$order" "$transfer" "$1" "$2" "$report"
    done
  done
done
