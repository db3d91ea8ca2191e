#pragma once
// Progress of a run for whoever is watching: on a terminal (stderr is a tty) a line now and
// then for a stage that runs longer than about two seconds; with `--progress json`, one JSON
// object per line on stderr for a station's supervisor:
//   {"stage":"surface.ball_pivoting","fraction":0.4375,"seconds":12.3}
// `fraction` is of the whole chain (stage i of n counts as i/n to (i+1)/n), never decreases,
// and ends at 1; `seconds` since the chain began. Without the option and without a tty,
// nothing is printed. Thread-safe; stageFraction is cheap enough for a loop's coarse steps.
#include <cstddef>
#include <string>

namespace dingdent::progress {

enum class Output { None, Terminal, Json };

void setOutput(Output output);
Output output();

// JSON lines go to this file descriptor instead of stderr (`dingdent batch` hands each scan's
// process its own stderr this way, while the scan's log takes fd 2). -1: stderr.
void setJsonDescriptor(int fd);
// Every JSON line also says which scan it is about: {"scan_index":3,"scan":"door.ply",...}.
void setJsonScan(long long index, const std::string& name);
// Seconds between JSON lines within a stage (default 0.5; 0: every update, for tests).
void setJsonInterval(double seconds);

// The chain runner: stage `index` (0-based) of `count` begins; it ends.
void beginStage(const std::string& name, std::size_t index, std::size_t count);
void endStage();

// A long stage: `fraction` (0..1) of its work is done. Lines are written at most about every
// half second (JSON) or two seconds (terminal), so callers need not count.
void stageFraction(double fraction);

}  // namespace dingdent::progress
