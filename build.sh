#!/usr/bin/env bash
# Penumbra build entry point. Usage:
#   ./build.sh demo    build Release, then run the demo on the embedded default assets (writes out/)
#   ./build.sh test    build Release and run every test through ctest (GL tests on EGL/llvmpipe)
#   ./build.sh asan    build the Asan type (AddressSanitizer + UBSan) and run every test under it
#   ./build.sh debug   build Debug and run every test
#   ./build.sh bench   build Release and run the benchmarks (see docs/PERFORMANCE.md)
#   ./build.sh package build Release, install it into a temporary prefix, build samples/ against
#                      it alone, and build the runtime alone with -fno-exceptions (EMBEDDING.md)
#   ./build.sh fuzz [SECONDS]  build the libFuzzer targets with clang in build/fuzz and run each
#                      SECONDS (default 15; docs/RELIABILITY.md)
#   ./build.sh deps    only install the Debian packages and the npm oracles (build/node)
set -euo pipefail
cd "$(dirname "$0")"
root=$(pwd)

# Debian 12 packages the build, the tests and the demo need (third_party_notes/ says why each).
packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libglm-dev libtbb-dev libopenexr-dev libstb-dev libtinygltf-dev nlohmann-json3-dev libcli11-dev
  libembree-dev libdraco-dev libopenmesh-dev libeigen3-dev zlib1g-dev
  libepoxy-dev libegl-dev libgl1-mesa-dri libegl-mesa0 libgles-dev libglfw3-dev libimgui-dev
  glslang-tools xvfb xauth
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
  python3 python3-matplotlib python3-pil
  blender-data assimp-testmodels
  libfilament-tools nodejs
  munge slurm-wlm
)

# npm packages the export tests run as oracles (tests/cli/export_*_test.cpp, tools/oracles/), pinned,
# installed into build/node only (never globally); third_party_notes/ says why each.
npm_packages=(three@0.187.0 gltf-validator@2.0.0-dev.3.10)

install_deps() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "build.sh: installing ${missing[*]}" >&2
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
}

install_node_oracles() {
  local prefix="$root/build/node" missing=() p
  for p in "${npm_packages[@]}"; do
    grep -qs "\"version\": \"${p##*@}\"" "$prefix/node_modules/${p%@*}/package.json" || missing+=("$p")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  if ! command -v npm >/dev/null; then
    # Debian's nodejs comes without npm (NodeSource's provides it, and conflicts with Debian's npm).
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends npm
  fi
  echo "build.sh: npm installing ${missing[*]} into $prefix" >&2
  mkdir -p "$prefix"
  npm install --prefix "$prefix" --save-exact --no-audit --no-fund "${missing[@]}"
}

jobs=$(nproc 2>/dev/null || echo 2)

configure_and_build() {  # $1 = build type, $2 = build dir, then extra cmake arguments
  local type=$1 dir=$2
  shift 2
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="$type" -DPENUMBRA_DATA_DIR="$root/../shared/data" "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
}

run_tests() {  # $1 = build dir, then extra ctest arguments
  # Headless GL: EGL on Mesa without a display; windows (editor) run under xvfb-run from ctest.
  export EGL_PLATFORM=surfaceless
  local dir=$1
  shift
  ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 900 "$@"
}

cmd=${1:-}
case "$cmd" in
  deps)
    install_deps
    install_node_oracles
    ;;
  demo)
    install_deps
    configure_and_build Release build/release
    EGL_PLATFORM=surfaceless "$root/tools/demo/run_demo.sh" "$root/build/release" "$root/out"
    ;;
  test)
    install_deps
    install_node_oracles
    configure_and_build Release build/release
    run_tests build/release
    ;;
  debug)
    install_deps
    install_node_oracles
    configure_and_build Debug build/debug
    run_tests build/debug
    ;;
  asan)
    install_deps
    install_node_oracles
    # The Google Benchmark programs are never run as tests: not built under the sanitizers.
    configure_and_build Asan build/asan -DPENUMBRA_BUILD_BENCHMARKS=OFF
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # Everything but GL with leak checks; the GL tests with address and UB checks only: in a process
    # holding Mesa llvmpipe's worker threads LeakSanitizer's stop-the-world tracer can itself crash
    # at exit (seen here), which would fail a passing test (docs/RELIABILITY.md).
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 run_tests build/asan -LE gl
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 run_tests build/asan -L gl
    ;;
  fuzz)
    install_deps
    JOBS="$jobs" tools/fuzz/run_fuzzers.sh "${2:-15}"
    ;;
  package)
    install_deps
    configure_and_build Release build/release
    tools/ci/check_package.sh build/release
    ;;
  bench)
    install_deps
    configure_and_build Release build/release
    for b in build/release/tests/penumbra-benchmark-*; do
      [ -x "$b" ] && "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
    done
    ;;
  *)
    sed -n '2,13p' "$0" >&2
    exit 1
    ;;
esac
