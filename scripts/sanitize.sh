#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UndefinedBehaviorSanitizer
# in build-asan and runs the test suite.
#
#   scripts/sanitize.sh [ctest arguments...]     e.g. scripts/sanitize.sh -R cli
#
# SANITIZE_TARGETS="motionsim_cli motionsim_cli_tests" builds only those
# targets (default: everything); BUILD_JOBS sets the build parallelism;
# SANITIZE_OPT="-O1 -g1" compiles faster than the default -O2 -g (CI uses it:
# the sanitizers see the same code paths, reports keep file and line).
#
# Exit status: ctest's (0 when every test passes under the sanitizers).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-asan
jobs=${BUILD_JOBS:-2}

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTIONSIM_SANITIZE=ON \
  -DMOTIONSIM_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="${SANITIZE_OPT:--O2 -g} -DNDEBUG"
if [[ -n ${SANITIZE_TARGETS:-} ]]; then
  # shellcheck disable=SC2086
  cmake --build "$build" -j"$jobs" --target $SANITIZE_TARGETS
else
  cmake --build "$build" -j"$jobs"
fi

# Leak checking stays on; a UB report fails the test (-fno-sanitize-recover is
# set by MOTIONSIM_SANITIZE, print_stacktrace makes the report useful).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Known leaks inside Assimp (linked by one test only) are suppressed; see the file.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp:print_suppressions=0}
cd "$build"
ctest --output-on-failure -j"$jobs" "$@"
