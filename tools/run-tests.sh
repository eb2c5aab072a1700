#!/bin/sh
# The whole test suite: install what is missing, build with warnings as errors and run every test
# (and the Slurm backend's test on a local cluster), then build again with clang under
# AddressSanitizer + UndefinedBehaviorSanitizer (with libFuzzer instrumentation, so the same build
# makes the fuzz targets), run the unit tests there and replay a fixed set of fuzz inputs per
# parser; any sanitizer report fails the run.
set -eu
cd "$(dirname "$0")/.."
sh tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRLNAV_WERROR=ON
cmake --build build -j2
ctest --test-dir build -j2 --output-on-failure
# The sweep's Slurm backend on a real single-node cluster (installed and started by the script).
sh tests/slurm/test_slurm.sh build
# rlnav without rendering, as on a node without libOSMesa: run, eval, local and Slurm sweeps.
cmake -S . -B build-norender -DCMAKE_BUILD_TYPE=Release -DRLNAV_WERROR=ON -DRLNAV_RENDER=OFF \
  -DRLNAV_BUILD_TESTS=OFF -DRLNAV_BUILD_BENCH=OFF -DRLNAV_BUILD_PYTHON=OFF
cmake --build build-norender -j2 --target rlnav
sh tests/norender/test_norender.sh build-norender slurm
sh tools/fuzz.sh configure
cmake --build build-fuzz -j2
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$PWD/tools/lsan.supp" \
  ctest --test-dir build-fuzz -j2 --output-on-failure -LE slow
# Every fuzz target on its seed corpus plus a fixed, seeded series of mutations (tests/fuzz/README.md).
sh tools/fuzz.sh check 2000
