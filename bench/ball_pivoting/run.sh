#!/usr/bin/env bash
# Ball pivoting, dingdent versus Open3D, side by side in one run on the same clouds, the same
# radii and the same normals. Prints, per cloud: seconds, triangles, boundary edges,
# non-manifold edges, and the ratio Open3D time / dingdent time.
#
#   bench/ball_pivoting/run.sh [BUILD_DIR]      (default BUILD_DIR: <repo>/build-bench)
#
# Needs Debian's python3-open3d (apt-get install python3-open3d) for /usr/bin/python3.
# Environment: SIZES="100k 1m 4m" (which panels), THREADS=2 (ours), WORK=<dir for the clouds>.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${1:-$repo/build-bench}"
sizes="${SIZES:-100k 1m 4m}"
threads="${THREADS:-2}"
work="${WORK:-$(mktemp -d -t dingdent-bpa-bench.XXXXXX)}"
mkdir -p "$work"
if ! /usr/bin/python3 -c 'import open3d' 2>/dev/null; then
  echo "run.sh: Open3D is missing for /usr/bin/python3 (apt-get install python3-open3d)" >&2
  exit 1
fi

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDINGDENT_BUILD_TESTS=OFF >/dev/null 2>&1
fi
cmake --build "$build" --target bench_ball_pivoting -j2 >/dev/null 2>&1 || { echo "build of bench_ball_pivoting failed in $build" >&2; exit 1; }
bin="$build/bin/bench_ball_pivoting"

stereo_pcd="$repo/../shared/data/table_scene_mug_stereo_textured.pcd"
clouds=""
for s in $sizes; do clouds="$clouds panel_$s"; done
if [ -f "$stereo_pcd" ]; then
  "$bin" generate "$work" "$stereo_pcd" >/dev/null
  clouds="$clouds stereo"
else
  echo "note: ../shared/data/table_scene_mug_stereo_textured.pcd not present, stereo scan skipped"
  "$bin" generate "$work" >/dev/null
fi

field() { sed -n "s/.*\b$1=\([^ ]*\).*/\1/p" <<<"$2"; }

echo "machine: $(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)"
echo "Open3D $(/usr/bin/python3 -c 'import open3d; print(open3d.__version__)' 2>/dev/null), dingdent threads=$threads"
printf '%-11s %9s %-14s | %8s %9s %8s %6s | %8s %9s %8s %6s | %7s\n' cloud points "radii (mm)" \
  "ours s" triangles boundary nonman "O3D s" triangles boundary nonman "O3D/us"
for c in $clouds; do
  ply="$work/$c.ply"
  ours="$("$bin" mesh "$ply" "$threads")"
  radii="$(field radii "$ours")"
  peer="$(/usr/bin/python3 "$here/open3d_bpa.py" "$ply" "$radii" "$work/$c.o3d.i32")"
  peer_topo="$("$bin" analyze "$ply" "$work/$c.o3d.i32")"
  os="$(field seconds "$ours")"; ps="$(field seconds "$peer")"
  printf '%-11s %9s %-14s | %8.2f %9s %8s %6s | %8.2f %9s %8s %6s | %6.1fx\n' "$c" "$(field points "$ours")" \
    "$(printf '%.3f,%.3f' ${radii//,/ })" "$os" "$(field triangles "$ours")" "$(field boundary_edges "$ours")" \
    "$(field non_manifold_edges "$ours")" "$ps" "$(field triangles "$peer_topo")" \
    "$(field boundary_edges "$peer_topo")" "$(field non_manifold_edges "$peer_topo")" \
    "$(awk -v a="$ps" -v b="$os" 'BEGIN { printf "%.2f", a / b }')"
done
[ -z "${WORK:-}" ] && rm -rf "$work"
exit 0
