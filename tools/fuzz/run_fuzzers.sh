#!/usr/bin/env bash
# Builds Penumbra's libFuzzer targets with clang at -O2 with line tables (enough for a crash's
# file:line, half the compile time of -g; libraries instrumented with
# -fsanitize=fuzzer-no-link,address,undefined, targets with -fsanitize=fuzzer,address,undefined) in
# build/fuzz, then runs each for SECONDS seconds on a corpus seeded from shared/data.
#
#   tools/fuzz/run_fuzzers.sh [SECONDS=60] [TARGET...]    e.g. tools/fuzz/run_fuzzers.sh 300
#
# Environment: BUILD_DIR (default build/fuzz), JOBS (ninja -j, default 2), DATA_DIR (default
# ../shared/data).
# Corpora grow in BUILD_DIR/fuzz-work/<target>/corpus; crashes, leaks and hangs are saved under
# BUILD_DIR/fuzz-work/<target>/artifacts/ and make the script exit non-zero. Summary lines
# ("<target>: N execs, ...") go to BUILD_DIR/fuzz-work/summary.txt.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds="${1:-60}"
shift || true
build="${BUILD_DIR:-$root/build/fuzz}"
jobs="${JOBS:-2}"
data="${DATA_DIR:-$root/../shared/data}"
all_targets=(penumbra_fuzz_pack_reader penumbra_fuzz_gltf_import penumbra_fuzz_mesh_file
             penumbra_fuzz_env_load)
if [ -d "$root/bake/plan" ]; then
  all_targets+=(penumbra_fuzz_scene_file)
fi
targets=("${@:-${all_targets[@]}}")

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPENUMBRA_FUZZ=ON \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DPENUMBRA_DATA_DIR="$data" -DPENUMBRA_FUZZ_SECONDS="$seconds" \
  -DPENUMBRA_BUILD_BENCHMARKS=OFF -DPENUMBRA_BUILD_EDITOR=OFF -DPENUMBRA_GL_TESTS=OFF >/dev/null
ninja -C "$build" -j"$jobs" penumbra_fuzz_pack_seeds "${targets[@]}"

mkdir -p "$build/fuzz-work"
summary="$build/fuzz-work/summary.txt"
status=0
for t in "${targets[@]}"; do
  log="$build/fuzz-work/$t.log"
  echo "== $t: ${seconds} s (log $log)"
  # The ctest wrapper (tests/fuzz/ctest/run_fuzz_test.cmake) seeds the corpus and runs the target.
  if ! ctest --test-dir "$build" -R "^${t}\$" -V >"$log" 2>&1; then
    status=1
    echo "!! $t FAILED: see $log and $build/fuzz-work/$t/artifacts/"
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | awk '{print $2}')
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | tail -1 | awk '{print $2}')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  corpus=$(find "$build/fuzz-work/$t/corpus" -type f | wc -l)
  line="$t: ${execs:-?} execs in ${seconds} s (${rate:-?}/s), cov ${cov:-?}, corpus ${corpus} files"
  echo "$line" | tee -a "$summary"
done
exit $status
