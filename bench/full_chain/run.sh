#!/usr/bin/env bash
# The whole default chain on a 1 M-point raw scan, against the target of issue 6: report.json
# in under 5 s, peak memory under 2 GB, on the project's 2-core machine. Runs
# `dingdent run SCAN --no-html` REPEAT times, then REPEAT times with the inspection page as
# `dingdent run` writes it by default, each under /usr/bin/time (wall clock, peak RSS), and
# prints per stage (from report.json's "stages"[].ms) the median seconds and share of the
# wall time, the time outside the stages (process start, reading the scan, report.json,
# report.html), the total wall, CPU use, peak RSS and the ratios to the target.
#
#   bench/full_chain/run.sh [BUILD_DIR]      (default BUILD_DIR: <repo>/build-bench)
#
# Environment: REPEAT=3 (runs of each kind), WORK=<dir for the scan and the runs; kept, and a
# scan already there is reused>, SCAN=<a scan of your own instead of bench/full_chain/scan.yaml's>,
# MIN_SIZE / MAX_SIZE / VIEWPOINT (defaults: the spec's operator range and scanner position),
# BASELINE=<another dingdent binary, e.g. an older commit's>: its runs alternate with ours (the
# load of a shared machine then weighs on both alike) and its columns are printed beside ours.
# POINTS=<N>: the same scan with target_points N (a denser scan of the same panel: 10000000 gives
# ~0.16 mm spacing) and N/10000 stray points (1000 at 10 M), made once into
# WORK as full_chain_<N>.ply. KINDS="nohtml" (default "nohtml html"): only those kinds of runs.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${1:-$repo/build-bench}"
repeat="${REPEAT:-3}"
min_size="${MIN_SIZE:-5}"
max_size="${MAX_SIZE:-50}"
viewpoint="${VIEWPOINT:-80,-150,900}"
work="${WORK:-$(mktemp -d -t dingdent-full-chain.XXXXXX)}"
mkdir -p "$work"
[ -x /usr/bin/time ] || { echo "run.sh: /usr/bin/time is missing (apt-get install time)" >&2; exit 1; }

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDINGDENT_BUILD_TESTS=OFF >/dev/null 2>&1
fi
nice -n 10 cmake --build "$build" --target dingdent_app -j2 >/dev/null 2>&1 || { echo "build of dingdent failed in $build" >&2; exit 1; }
bin="$build/bin/dingdent"
grep -q 'CMAKE_BUILD_TYPE:STRING=Release' "$build/CMakeCache.txt" || echo "warning: $build is not a Release build"

if [ -n "${POINTS:-}" ]; then
  scan="${SCAN:-$work/full_chain_$POINTS.ply}"
  if [ ! -f "$scan" ]; then
    sed -e "s/name: full_chain_1m/name: full_chain_$POINTS/" -e "s/target_points: 1000000/target_points: $POINTS/" \
        -e "s/outliers: {count: 200,/outliers: {count: $((POINTS / 10000)),/" "$here/scan.yaml" >"$work/scan_$POINTS.yaml"
    "$bin" synth "$work/scan_$POINTS.yaml" --output "$work" >/dev/null
  fi
else
  scan="${SCAN:-$work/full_chain_1m.ply}"
  if [ ! -f "$scan" ]; then
    "$bin" synth "$here/scan.yaml" --output "$work" >/dev/null
  fi
fi

echo "machine: $(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)"
echo "commit: $(git -C "$repo" log -1 --format='%h %s' 2>/dev/null || echo unknown)"
echo "scan: $(basename "$scan"), --min-size $min_size --max-size $max_size --viewpoint $viewpoint, $repeat runs each"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"

runs=()
run_one() {  # label binary kind i
  local out="$work/run_${1}_${3}_$4"
  local flags=(--quiet)
  [ "$3" = nohtml ] && flags+=(--no-html)
  /usr/bin/time -f '%e %M %U %S' -o "$out.time" \
    "$2" run "$scan" --min-size "$min_size" --max-size "$max_size" --viewpoint "$viewpoint" \
    --output "$out" "${flags[@]}" >"$out.stdout" 2>"$out.stderr" \
    || { echo "run failed: see $out.stderr" >&2; exit 1; }
  runs+=("$1 $3:$out")
}
for kind in ${KINDS:-nohtml html}; do
  for i in $(seq 1 "$repeat"); do
    [ -n "${BASELINE:-}" ] && run_one baseline "$BASELINE" "$kind" "$i"
    run_one ours "$bin" "$kind" "$i"
  done
done
echo "load after:  $(cut -d' ' -f1-3 /proc/loadavg)"

/usr/bin/python3 "$here/table.py" "${runs[@]}"
[ -z "${WORK:-}" ] && rm -rf "$work"
exit 0
