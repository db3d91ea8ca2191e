# Shared by the scripts in this folder: install what is missing (Debian 12 packages, by
# name) and build into build/. Sourced, not run.
set -euo pipefail
DINGDENT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DINGDENT_BUILD="${DINGDENT_BUILD:-$DINGDENT_ROOT/build}"
# ccache keys on paths relative to the checkout, so that clones and worktrees elsewhere share
# one cache (a clean clone for CI, a worktree per branch).
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$DINGDENT_ROOT}"
DINGDENT_PACKAGES=(build-essential cmake ccache pkg-config libpcl-dev libeigen3-dev libyaml-cpp-dev libgtest-dev
                   libcli11-dev nlohmann-json3-dev libtbb-dev zlib1g-dev xvfb xauth chromium)
# report.html's 3D view: the build runs `npm ci` of web/ (three.js, and for its browser test
# playwright-core and pngjs); the test drives Debian's chromium. node and npm by command, not
# by package: a NodeSource nodejs already ships npm and conflicts with Debian's npm package.
DINGDENT_NODE_PACKAGES=(nodejs npm)

dingdent_install_deps() {
  local missing=()
  for p in "${DINGDENT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  command -v node >/dev/null 2>&1 || missing+=("${DINGDENT_NODE_PACKAGES[0]}")
  command -v npm >/dev/null 2>&1 || missing+=("${DINGDENT_NODE_PACKAGES[1]}")
  if [ ${#missing[@]} -gt 0 ]; then
    echo "dingdent: installing ${missing[*]}" >&2
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

dingdent_build() {
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  cmake -S "$DINGDENT_ROOT" -B "$DINGDENT_BUILD" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$DINGDENT_BUILD" -j "$jobs"
}
