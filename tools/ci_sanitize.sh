#!/bin/sh
# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer: a
# full build with -DGLANZ_SANITIZE=ON in build-asan, then ctest there. Any
# sanitizer report fails the test that triggered it (UBSan does not recover).
#
#   tools/ci_sanitize.sh [-jN]      (default: all cores)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-asan"
jobs=${1:--j$(nproc)}

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGLANZ_SANITIZE=ON
ninja -C "$build" "$jobs" glanz glanz_tests

# Embree, TBB and OpenImageIO are not instrumented: leaks inside them are
# not ours, and they keep threads and caches alive until exit.
# OpenImageIO 2.4's TextureSystem::destroy frees its implementation through
# the base class with a sized delete, a type mismatch inside the library
# (reported from OpenImageIO's own frame), so that check is off.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1:check_initialization_order=1:new_delete_type_mismatch=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# The Python module and the farm are the release build's (an ASan module
# would need the runtime preloaded into Python); their tests run there.
ctest --test-dir "$build" --output-on-failure -j 2 --timeout 600 -E '^(python\.|farm_)'
