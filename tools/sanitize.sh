#!/usr/bin/env bash
# Build the tests with AddressSanitizer + UndefinedBehaviorSanitizer, or ThreadSanitizer, and
# run them. Usage: tools/sanitize.sh [address|thread]   (default: address)
# ThreadSanitizer needs an OpenMP runtime it understands: libgomp is not instrumented, so the
# thread build uses clang with LLVM's libomp (Debian: clang, libomp-dev), built with TSan
# annotations, which is the documented way to check OpenMP code for races.
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-address}
case $kind in
  address)
    # -O1, the optimisation AddressSanitizer's documentation recommends: this tree compiles in
    # about half the time of -O2 (measured per file: 13-34 s against 28-80 s on a busy core),
    # which is most of what this step costs in CI (-g1 comes with GRAINFLOW_SANITIZE; without
    # NDEBUG, Eigen checks its own assertions too)
    # only what the tests run: the suite and the command line
    BUILD_DIR=build-asan BUILD_TARGET="grainflow_tests grainflow" \
      CMAKE_ARGS="-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -DGRAINFLOW_NATIVE=OFF -DGRAINFLOW_BUILD_BENCHMARKS=OFF -DGRAINFLOW_SANITIZE=address,undefined" \
      tools/setup.sh
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
    # left out (they run in the ordinary suite): the long sheared runs (hard cases, steady shear,
    # thread determinism, run lengths), which run the same kernels as the short runs kept here,
    # 5x slower under ASan; the CLI tests that stop and resume whole processes (signals and
    # clones, not memory) or time progress lines (51 s under ASan on a busy machine);
    # install.consumer, which links a plain (uninstrumented) project against the instrumented
    # engine and cannot link without the sanitizer runtime. CI took 25 to 28 minutes with this
    # step at -O2 over the whole tree, 19.5 minutes (1169 s) with -O1 and the two targets, and
    # 16 minutes (958 s) with -g1 and the front end and suite at -O0 (CMakeLists.txt). Also left
    # out since 2026-12-25: three long physics runs added later (FIRE against the dashpots' long
    # waves, a weak ring's significance, tiled copies forgetting each other under shear), 69, 54
    # and 19 s under ASan, whose kernels the short FIRE, ringing and tiling tests kept here run;
    # with them this step's suite took 261 s of a CI run of 1078 s.
    ctest --test-dir build-asan -j2 --output-on-failure \
      -E "HardCases\.|SteadyShear\.|ThreadDeterminism\.|ShearRun\.(TargetError|PsiTarget)|Preparation\.FireTakesOutTheLongWaves|PsiRinging\.AWeakRing|TiledPacking\.ShearedCopiesForget|cli\.(clone_resume|sigint_resume|kill_resume|run_progress)|install\.consumer"
    ;;
  thread)
    for p in clang libomp-dev; do
      dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
        { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq clang libomp-dev >/dev/null; break; }
    done
    BUILD_DIR=build-tsan CMAKE_ARGS="-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINFLOW_NATIVE=OFF -DGRAINFLOW_BUILD_BENCHMARKS=OFF -DGRAINFLOW_SANITIZE=thread" \
      tools/setup.sh
    export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
    # (the other Parallel tests grow the team to 7 threads, and TSan then reports races inside
    # libomp's own mutex set-up, not in grainflow)
    # the multi-threaded tests: the chunk claims, determinism, elastic gas, neighbour list, sorting, the sweep scheduler and database
    ctest --test-dir build-tsan --output-on-failure -R "Parallel.ChunkClaims|ThreadDeterminism|ElasticGas|VerletList|GrainSorting|Scheduler|ResultsDatabase"
    ;;
  *) echo "usage: tools/sanitize.sh [address|thread]" >&2; exit 2 ;;
esac
