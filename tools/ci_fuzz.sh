#!/bin/sh
# The libFuzzer targets: builds them with clang (-DGLANZ_FUZZ=ON) in
# build-fuzz, replays every seed in tests/fuzz/corpus_* once (reproducers of
# bugs stay there as regression tests), then fuzzes each target for a bounded
# time from the seeds that passed. Exits non-zero on any crash, sanitizer
# report, out-of-memory or timeout; libFuzzer writes the input that caused it
# to build-fuzz/artifacts/.
#
#   tools/ci_fuzz.sh [SECONDS]      (default 60 per target)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-fuzz"
seconds=${1:-60}

CXX=${CXX:-clang++} cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DGLANZ_FUZZ=ON -DGLANZ_TESTS=OFF
ninja -C "$build" -j"$(nproc)" fuzz_scene fuzz_mesh fuzz_ply fuzz_obj

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
mkdir -p "$build/artifacts"
status=0
for target in scene mesh ply obj; do
    seeds="$root/tests/fuzz/corpus_$target"
    work="$build/corpus_$target"  # grows while fuzzing; the seeds stay untouched
    rm -rf "$work"                # from the seeds alone: the same run each time
    mkdir -p "$work"
    echo "== fuzz_$target: replaying the seeds"
    for seed in "$seeds"/*; do
        if "$build/fuzz_$target" -rss_limit_mb=2048 -timeout=30 -artifact_prefix="$build/artifacts/$target-" \
            "$seed" >"$build/replay.log" 2>&1; then
            cp "$seed" "$work/"
        else
            echo "FAILED: $seed"
            tail -n 20 "$build/replay.log"
            status=1
        fi
    done
    echo "== fuzz_$target: fuzzing for $seconds s"
    # A fixed seed and a fresh working corpus: the same run every time, so a
    # failure reproduces.
    if ! "$build/fuzz_$target" -seed=1 -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=30 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="$build/artifacts/$target-" "$work" 2>"$build/fuzz_$target.log"; then
        tail -n 60 "$build/fuzz_$target.log"
        # A memory error or abort whose innermost known frame is inside
        # Assimp is Assimp's (Debian's 5.2.4), not glanz's: reported, kept
        # under artifacts/, and listed in docs/robustness.md; it does not fail CI.
        # Anything else does.
        first=$(sed -n '/ERROR: /,$p' "$build/fuzz_$target.log" | grep -m1 -oE 'in glanz::|libassimp' || true)
        if [ "$first" = "libassimp" ]; then
            echo "NOTE: fuzz_$target stopped on a crash inside Assimp (third-party); see build-fuzz/artifacts/"
        else
            status=1
        fi
    else
        tail -n 12 "$build/fuzz_$target.log"
    fi
done
exit $status
