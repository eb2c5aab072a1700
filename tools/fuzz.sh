#!/bin/sh
# The libFuzzer targets (tests/fuzz/README.md).
#   sh tools/fuzz.sh configure              the clang ASan + UBSan + libFuzzer build in build-fuzz/
#   sh tools/fuzz.sh build                  configure, then build the fuzz targets
#   sh tools/fuzz.sh run SECONDS [TARGET]...  fuzz each target that long; findings in build-fuzz/findings/
#   sh tools/fuzz.sh check [RUNS]           a fixed, seeded number of inputs per target (CI)
set -eu
cd "$(dirname "$0")/.."
ALL="ascii_map ros_map world config urdf mesh mesh_scene recording checkpoint sweep_spec manifest xacro npy sdf"
B=build-fuzz
LIMITS="-rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=25"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions="$PWD/tools/lsan.supp"
# assimp hangs on many malformed meshes; the loader gives it 10 s in a child process, the fuzzer 2 s
# (a hang costs its time limit, and each found one is a refused file, not a finding).
export RLNAV_MESH_TIMEOUT_S="${RLNAV_MESH_TIMEOUT_S:-2}"
dict() { [ -f "tests/fuzz/$1.dict" ] && echo "-dict=tests/fuzz/$1.dict" || true; }
# The sanitizer build (tools/run-tests.sh builds its unit tests here too): clang, ASan + UBSan,
# libFuzzer instrumentation, -O1 -g1 (line numbers in reports, half the compile time of -O2 -g);
# linked with lld (an ASan test binary links in 0.6 s instead of 2.7 s with ld.bfd).
configure() {
  CC=clang CXX=clang++ cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DRLNAV_FUZZ=ON -DRLNAV_WERROR=ON \
    -DRLNAV_BUILD_BENCH=OFF -DRLNAV_BUILD_PYTHON=OFF -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld
}
case "${1:-}" in
configure)
  configure
  ;;
build)
  configure
  targets=""
  for t in $ALL; do targets="$targets --target fuzz_$t"; done
  # shellcheck disable=SC2086
  cmake --build "$B" -j2 $targets
  ;;
run)
  secs=${2:?seconds}
  shift 2
  mkdir -p "$B/findings"
  for t in ${*:-$ALL}; do
    mkdir -p "$B/corpus/$t"
    echo "== fuzz_$t, $secs s"
    log="$B/findings/$t.log"
    # shellcheck disable=SC2046
    "$B/bin/fuzz_$t" -max_total_time="$secs" $LIMITS $(dict "$t") -print_final_stats=1 \
      -artifact_prefix="$B/findings/$t-" "$B/corpus/$t" "tests/fuzz/corpus/$t" > "$log" 2>&1 || true
    # The summary: executions, coverage (edges) and features at the end, and any finding.
    execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
    cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1 || true)
    echo "fuzz_$t: $execs executions, $cov"
    grep -E 'ERROR|Test unit written|fuzz finding' "$log" || true
  done
  ;;
check)
  runs=${2:-2000}
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  for t in $ALL; do
    mkdir -p "$tmp/$t"
    n=$runs
    # A mesh input costs a fork (assimp runs in a child process): a tenth of the inputs.
    [ "$t" = mesh ] && n=$((runs / 10))
    # shellcheck disable=SC2046
    "$B/bin/fuzz_$t" -runs="$n" -seed=1 $LIMITS $(dict "$t") -artifact_prefix="$tmp/$t-" "$tmp/$t" \
      "tests/fuzz/corpus/$t" > "$tmp/$t.log" 2>&1 || { tail -40 "$tmp/$t.log"; echo "fuzz: fuzz_$t FAILED" >&2; exit 1; }
    echo "fuzz: fuzz_$t: $(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$tmp/$t.log" || echo done)"
  done
  ;;
*)
  echo "usage: sh tools/fuzz.sh configure | build | run SECONDS [TARGET...] | check [RUNS]" >&2
  exit 2
  ;;
esac
