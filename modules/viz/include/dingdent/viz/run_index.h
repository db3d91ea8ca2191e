#pragma once
// OUT_DIR/index.html over the runs of `dingdent batch` or `dingdent experiment`: one row per
// scan with its thumbnail (RUN_DIR/thumbnail.png, embedded; drawn from the run's mesh when
// the folder has none), its counts from report.json and a link to its report.html. One
// self-contained file, written atomically; a run without report.json is listed with its
// status and error.
#include <filesystem>
#include <string>
#include <vector>

namespace dingdent::viz {

struct IndexEntry {
  std::string label;             // what the row is called: the scan, or chain/point/set/scan
  std::filesystem::path run_dir; // the run's output folder
  std::string status;            // "ok", "skipped", "failed", ...
  std::string error;             // when failed
};

struct RunIndexResult {
  std::filesystem::path path;  // OUT_DIR/index.html
  std::size_t rows = 0, with_report = 0, thumbnails = 0;
};

// Throws InputError naming the file when it cannot be written.
RunIndexResult writeRunIndex(const std::filesystem::path& out_dir, const std::string& title, const std::vector<IndexEntry>& entries);

}  // namespace dingdent::viz
