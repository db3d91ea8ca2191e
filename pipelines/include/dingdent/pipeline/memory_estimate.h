#pragma once
// How much memory one scan's run will take, estimated from its point count before any stage
// runs, so that a scan too large for the machine is refused with a one-line error instead of
// being killed by the kernel half-way. The figures per stage are measured peaks (VmHWM) on
// 1 M and 4 M point clouds through the default chain: docs/performance.md, "Memory".
#include <cstdint>
#include <string>
#include <vector>

namespace dingdent::pipeline {

// Peak resident bytes the stage adds, per input point (a stage's data stay in the run's
// context until the end, so the peaks add up). Unknown types get a conservative figure.
double stageBytesPerPoint(const std::string& stage_type);

// Bytes per point held by the scan as read (the cloud, and for a mesh its triangles).
double inputBytesPerPoint(bool mesh_input);

// The estimated peak resident memory of a run: the process's fixed size, the input, and
// every stage that will run, in bytes.
std::uint64_t estimateRunBytes(std::uint64_t points, bool mesh_input, const std::vector<std::string>& stage_types);

// MemTotal of /proc/meminfo's text in bytes, 0 when absent.
std::uint64_t memTotalBytes(const std::string& meminfo_text);

// The default --max-memory: 75% of the physical memory (MemTotal of /proc/meminfo); 0 when
// it cannot be read (then no limit is applied).
std::uint64_t defaultMaxMemoryBytes();

// "--max-memory" values: "12G", "800M", "16GB", "0.5T", or a plain number of bytes; 0 means
// no limit. Throws InputError("--max-memory", ...) for anything else.
std::uint64_t parseMemorySize(const std::string& text);

// "3.4 GB" (decimal units, one decimal).
std::string formatBytes(std::uint64_t bytes);

}  // namespace dingdent::pipeline
