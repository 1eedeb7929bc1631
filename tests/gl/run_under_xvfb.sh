#!/bin/sh
# Runs a windowed GL program under a virtual X server. Missing xvfb-run FAILS under CI=true, and is
# a ctest skip (77) elsewhere.
if ! command -v xvfb-run >/dev/null 2>&1; then
  if [ "$CI" = true ] || [ "$CI" = 1 ]; then
    echo "xvfb-run is missing and CI=true: failing (install xvfb)" >&2
    exit 1
  fi
  echo "xvfb-run is missing: skipped (set CI=true to make this a failure)" >&2
  exit 77
fi
# Under the Asan build type a windowed program runs without leak checking: GLFW's X11 and Mesa
# driver modules are unloaded before LeakSanitizer reports, so their two at-exit allocations
# (112 bytes) cannot be attributed or suppressed by name. The same scene, render and GL code runs
# leak-checked in the headless tests. Address and UB checks stay on.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
export ASAN_OPTIONS
exec xvfb-run -a -s "-screen 0 1024x768x24" "$@"
