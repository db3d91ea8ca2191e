#pragma once
// `dingdent batch --watch IN_DIR --output OUT_DIR`: a station's scanner drops files into
// IN_DIR; each scan file (by extension; names starting with '.' are ignored) is run once, when
// complete: `--watch-ready stable` (default) when its size and modification time have not
// changed for --watch-settle seconds, `--watch-ready marker` when FILE.done appears beside it
// (for scanners that pause while writing). Polling (every --watch-poll seconds), not inotify:
// it works the same on network folders, where inotify sees no other machine's writes.
//
// OUT_DIR/watch-state.json is the record of the finished scans (in the order they finished),
// rewritten atomically after each one, and OUT_DIR/summary.csv is made from it: a restart,
// even after SIGKILL, reads it and neither redoes a finished scan nor loses one (a scan
// running at the kill dies with the watcher and runs again). A file is known by its name: a
// new file under a finished file's name is not run again.
//
// It ends cleanly on SIGTERM or SIGINT (running scans are stopped and left for the next
// start; exit 0) or after --watch-exit-when-idle seconds with nothing running and nothing
// waiting to become complete (exit 0, or 1 when a recorded scan failed).
#include "batch_support.h"

namespace dingdent::app {

inline constexpr const char* kWatchStateName = "watch-state.json";

int watchFolder(const BatchArgs& args, const BatchSetup& setup);

}  // namespace dingdent::app
