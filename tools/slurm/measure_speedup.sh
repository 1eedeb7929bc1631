#!/usr/bin/env bash
# Speed-up of `penumbra-bake scene --slurm` on the local one-node cluster (docs/DISTRIBUTED.md):
# wall time of the whole driver (plan, submit, tasks, merge) at 1, 2 and 4 tasks of one CPU each,
# against the one-process bake at 1 and 2 threads, on a generated scene whose work is one hero
# grid (vertex blocks); and the overhead per task, from a scene with almost no work.
#
#   tools/slurm/measure_speedup.sh BUILD_DIR [REPEATS] [GRID_QUADS] [RAYS]
#
# Prints medians of REPEATS runs (default 3) as a Markdown table. Starts its own cluster through
# local_slurm.sh; needs munge and slurm-wlm.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ -z "${SLURM_CONF:-}" ]; then exec "$here/local_slurm.sh" -- "$0" "$@"; fi
build=$(cd "${1:?usage: measure_speedup.sh BUILD_DIR [REPEATS] [GRID_QUADS] [RAYS]}" && pwd)
repeats=${2:-3}
quads=${3:-200}
rays=${4:-512}
tool="$build/bake/cli/penumbra-bake"
[ -x "$tool" ] || { echo "measure_speedup.sh: $tool not built" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/penumbra-speedup.XXXXXX")
trap 'rm -rf "$work"' EXIT
map=/usr/share/blender/datafiles/studiolights/world/studio.exr
cube=/usr/share/assimp/models/OFF/Cube.off

python3 - "$work" "$quads" "$rays" "$map" "$cube" <<'EOF'
import json, sys
work, n, rays, env, cube = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
with open(f"{work}/grid.obj", "w") as f:
    for j in range(n + 1):
        for i in range(n + 1):
            f.write(f"v {-2 + 4 * i / n} {0.1 * ((i * 7 + j * 13) % 5) / 5} {-2 + 4 * j / n}\n")
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i + 1
            b, c = a + 1, a + n + 1
            f.write(f"f {a} {c} {b}\nf {b} {c} {c + 1}\n")
envs = [{"name": "studio", "map": env}]
heavy = {"version": 1, "name": "heavy", "environments": envs, "objects": [
    {"name": "grid", "mesh": "grid.obj", "hero": True,
     "effects": {"shadowed": {"order": 3, "rays": rays}}},
    {"name": "box", "mesh": cube, "transform": {"translation": [0, 0.2, 0], "scale": [0.5, 0.5, 0.5]},
     "effects": {"shadowed": {"order": 3, "rays": 64, "refine": False}}}]}
light = {"version": 1, "name": "light", "environments": envs, "objects": [
    {"name": f"c{k}", "mesh": cube, "transform": {"translation": [3 * k, 0, 0]},
     "effects": {"shadowed": {"order": 3, "rays": 16}}} for k in range(8)]}
json.dump(heavy, open(f"{work}/heavy.json", "w"))
json.dump(light, open(f"{work}/light.json", "w"))
EOF

# Median wall seconds of REPEATS runs of a command (fresh output directory each time).
median() {
  local times=() t0 t1 k
  for ((k = 0; k < repeats; k++)); do
    rm -rf "$work/out"
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
    t1=$(date +%s.%N)
    times+=("$(echo "$t1 - $t0" | bc)")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {printf "%.2f", a[int((NR+1)/2)]}'
}

echo "| scene | run | wall s (median of $repeats) |"
echo "|---|---|---:|"
for scene in heavy light; do
  for t in 1 2; do
    echo "| $scene | one process, --threads $t | $(median "$tool" scene "$work/$scene.json" -o "$work/out" --threads "$t" --quiet) |"
  done
  for n in 1 2 4 8; do
    [ "$scene" = heavy ] && [ "$n" = 8 ] && continue
    echo "| $scene | --slurm --shards $n | $(median "$tool" scene "$work/$scene.json" -o "$work/out" --slurm --shards "$n" --quiet) |"
  done
done
echo
echo "nproc $(nproc), load $(cut -d' ' -f1-3 /proc/loadavg), grid $(( (quads + 1) * (quads + 1) )) vertices x $rays rays"
