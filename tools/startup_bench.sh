#!/bin/sh
# Start-up cost of the glanz command line: each command run K times, the
# median wall time in ms and the largest maximum RSS in MB, for each glanz
# binary named (e.g. main's build against this one). Not a test: the
# figures depend on the machine and its load.
#
#   tools/startup_bench.sh [-k K] GLANZ... (default: build/glanz)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
k=11
if [ "${1:-}" = "-k" ]; then k=$2; shift 2; fi
[ $# -gt 0 ] || set -- "$root/build/glanz"
[ -x /usr/bin/time ] || { echo "startup_bench.sh: needs /usr/bin/time (Debian package time)" >&2; exit 2; }

tmp=$(mktemp -d /tmp/glanz_startup.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
scene="$root/scenes/cornell_point.json"
printf '{"image": {"width": 64,, "height": 48}}\n' > "$tmp/bad.json"
small="--set image.width=64 --set image.height=48 --quiet"

# One command K times: "median_ms max_rss_mb exit_status".
measure() {
    : > "$tmp/ms"
    : > "$tmp/kb"
    i=0
    while [ $i -lt "$k" ]; do
        t0=$(date +%s%N)
        set +e
        /usr/bin/time -o "$tmp/rss" -f %M "$@" > /dev/null 2>&1
        status=$?
        set -e
        t1=$(date +%s%N)
        echo $(( (t1 - t0) / 1000 )) >> "$tmp/ms"
        tail -n 1 "$tmp/rss" >> "$tmp/kb"
        i=$((i + 1))
    done
    ms=$(sort -n "$tmp/ms" | awk '{v[NR] = $1} END {printf "%.1f", v[int((NR + 1) / 2)] / 1000}')
    mb=$(sort -n "$tmp/kb" | tail -n 1 | awk '{printf "%.1f", $1 / 1024}')
    echo "$ms $mb $status"
}

printf '%-10s %-34s %10s %10s %5s\n' binary command "median ms" "max MB" exit
n=0
for glanz in "$@"; do
    n=$((n + 1))
    for c in help info bad png exr; do
        case $c in
        help) r=$(measure "$glanz" --help); what="--help" ;;
        info) r=$(measure "$glanz" info "$scene"); what="info cornell_point.json" ;;
        bad) r=$(measure "$glanz" info "$tmp/bad.json"); what="info bad.json (JSON error)" ;;
        png) r=$(measure "$glanz" render "$scene" -o "$tmp/out.png" $small); what="render 64x48 -o out.png" ;;
        exr) r=$(measure "$glanz" render "$scene" -o "$tmp/out.exr" $small); what="render 64x48 -o out.exr" ;;
        esac
        printf '%-10s %-34s %10s %10s %5s\n' "#$n" "$what" $r
    done
done
n=0
for glanz in "$@"; do n=$((n + 1)); echo "#$n: $glanz"; done
