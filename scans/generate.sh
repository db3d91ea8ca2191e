#!/bin/sh
# Rebuilds every scan set from its spec: scans/chapter (the chapter's sets; the small ones
# are committed, the smoothed copies are not) and scans/sweep (not committed).
#   scans/generate.sh [path/to/dingdent]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-dingdent}
"$bin" synth "$here/chapter.yaml" --output "$here/chapter"
"$bin" synth "$here/sweep.yaml" --output "$here/sweep"
