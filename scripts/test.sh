#!/usr/bin/env bash
# Builds everything and runs every test suite, from a fresh Debian 12 machine.
#   scripts/test.sh             GCC, release build with debug info, in build/
#   scripts/test.sh --sanitize  GCC, AddressSanitizer + UndefinedBehaviorSanitizer, in build-asan/
#   scripts/test.sh --clang     Clang 14, Release, in build-clang/
#   scripts/test.sh --fuzz      Clang 14, libFuzzer with ASan and UBSan, in build-fuzz/: the fuzz
#                               targets (fuzz/), each run over its seed corpus and regressions,
#                               then fuzzed for WHEELWEAR_FUZZ_SECONDS (default 20)
#   scripts/test.sh --tsan      GCC, ThreadSanitizer, in build-tsan/: the tests labelled
#                               "threads" (the lifecycle, hub, executors and storage in process;
#                               Debian's gRPC and Abseil are not instrumented, so the daemon's
#                               own process would only report their internals)
#   scripts/test.sh --tidy      clang-tidy (the committed .clang-tidy, every warning an error) on
#                               the first-party sources changed in the last 30 commits (since
#                               $WHEELWEAR_TIDY_BASE when set), compiled as in build/
# Warnings are errors here (WHEELWEAR_WERROR=ON); a user's own build keeps them as warnings.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

sanitize=OFF
tsan=OFF
tidy=OFF
fuzz=OFF
build_dir=build
build_type=RelWithDebInfo
compilers=()
case "${1:-}" in
  --sanitize) sanitize=ON; build_dir=build-asan ;;
  --tsan) tsan=ON; build_dir=build-tsan ;;
  --tidy) tidy=ON ;;
  --fuzz)
    fuzz=ON
    build_dir=build-fuzz
    build_type=RelWithDebInfo
    compilers=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14)
    ;;
  --clang)
    build_dir=build-clang
    build_type=Release
    compilers=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14)
    ;;
  "") ;;
  *) echo "usage: scripts/test.sh [--sanitize | --clang | --tsan | --fuzz | --tidy]" >&2; exit 2 ;;
esac

./scripts/bootstrap.sh
./scripts/check-format.sh

# Let ccache hit across checkouts in other folders (CI clones elsewhere).
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" "${compilers[@]}" \
  -DWHEELWEAR_SANITIZE="$sanitize" -DWHEELWEAR_TSAN="$tsan" -DWHEELWEAR_FUZZ="$fuzz" \
  -DWHEELWEAR_WERROR=ON -DWHEELWEAR_BUILD_BENCH=ON -DWHEELWEAR_REQUIRE_PYTHON=ON \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
if [ "$tidy" = ON ]; then
  # The generated API headers must exist for the sources that include them.
  cmake --build "$build_dir" -j 2 --target wheelwear_proto
  base=${WHEELWEAR_TIDY_BASE:-$(git rev-parse -q --verify HEAD~30 || git rev-list --max-parents=0 HEAD)}
  mapfile -t files < <(git diff --name-only --diff-filter=d "$base" HEAD -- \
    'base/*.cc' 'sim/*.cc' 'api/*.cc' 'storage/*.cc' 'server/*.cc' 'client/*.cc')
  if [ "${#files[@]}" -eq 0 ]; then
    echo "clang-tidy: no first-party source changed since $base"
    exit 0
  fi
  echo "clang-tidy: ${#files[@]} sources changed since $(git rev-parse --short "$base")"
  printf '%s\n' "${files[@]}" |
    xargs -P 2 -n 1 clang-tidy -p "$build_dir" --quiet --warnings-as-errors='*'
  exit 0
fi
if [ "$fuzz" = ON ]; then
  cmake --build "$build_dir" -j 2 --target fuzz_all
  ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$build_dir" --output-on-failure -j 2 -L fuzz --no-tests=error
  exit 0
fi
if [ "$tsan" = ON ]; then
  targets=(storage_database_test storage_stores_test storage_crash_test storage_writer_test
           event_hub_test server_pieces_test job_manager_test server_auth_test life_threads_test
           life_checkpoint_test)
  cmake --build "$build_dir" -j 2 --target "${targets[@]}"
  TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
    ctest --test-dir "$build_dir" --output-on-failure -j 2 --timeout 600 -L threads --no-tests=error
  exit 0
fi
# Two jobs: the machines have 2 cores, and gRPC translation units take ~600 MB each.
cmake --build "$build_dir" -j 2
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build_dir" --output-on-failure -j 2 --timeout 600
