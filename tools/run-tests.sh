#!/bin/sh
# The whole test suite: install what is missing, build with warnings as errors and run every test
# (and the Slurm backend's test on a local cluster), then build again under AddressSanitizer + UndefinedBehaviorSanitizer and run the unit tests
# there; any sanitizer report fails the run.
set -eu
cd "$(dirname "$0")/.."
sh tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRLNAV_WERROR=ON
cmake --build build -j2
ctest --test-dir build -j2 --output-on-failure
# The sweep's Slurm backend on a real single-node cluster (installed and started by the script).
sh tests/slurm/test_slurm.sh build
# -O1 -g1: half the compile time of -O2 -g, line numbers in reports, tests still quick.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DRLNAV_WERROR=ON -DRLNAV_SANITIZE=ON -DRLNAV_BUILD_BENCH=OFF -DRLNAV_BUILD_PYTHON=OFF
cmake --build build-asan -j2
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$PWD/tools/lsan.supp" \
  ctest --test-dir build-asan -j2 --output-on-failure -LE slow
