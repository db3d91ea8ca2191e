#include "dingdent/viz/run_index.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>
#include <sstream>

#include "base64.h"
#include "html_escape.h"
#include "dingdent/common/error.h"
#include "dingdent/common/format.h"
#include "dingdent/common/log.h"
#include "dingdent/viz/run_folder.h"
#include "dingdent/viz/run_thumbnail.h"
#include "vtk_png.h"

namespace dingdent::viz {
namespace fs = std::filesystem;
namespace {

std::string esc(const std::string& s) { return detail::htmlEscape(s); }

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The run's thumbnail: the one `dingdent run` left, else drawn now from its mesh.
std::string thumbnail(const fs::path& run_dir) {
  std::error_code ec;
  if (fs::is_regular_file(run_dir / "thumbnail.png", ec)) return readFile(run_dir / "thumbnail.png");
  try {
    return runThumbnailPng(loadRunFolder(run_dir));
  } catch (const std::exception& e) {
    log::warn(run_dir.string() + ": no thumbnail (" + e.what() + ")");
    return {};
  }
}

// A link from the index to a file of the run, relative so that the folder can be moved.
std::string link(const fs::path& out_dir, const fs::path& file) {
  std::error_code ec;
  const fs::path rel = fs::relative(file, out_dir, ec);
  return (ec || rel.empty() ? file : rel).generic_string();
}

const char* kIndexStyle = R"(
body{font-family:"DejaVu Sans",Arial,sans-serif;margin:24px auto;max-width:1280px;color:#1b1d22;background:#fafbfc}
h1{font-size:24px;margin:0 0 8px}.meta{color:#555b66;font-size:14px}
table{border-collapse:collapse;width:100%;font-size:14px;background:#fff}th,td{border:1px solid #d8dce3;padding:5px 8px;text-align:right;vertical-align:middle}
th{background:#eef1f5}td.l,th.l{text-align:left}td.failed{color:#b3261e}img{display:block;width:240px;border:1px solid #e3e6eb}
)";

void writeRow(std::ostringstream& h, const fs::path& out_dir, const IndexEntry& e, RunIndexResult& result) {
  std::error_code ec;
  const fs::path report = e.run_dir / "report.json";
  const bool has_report = fs::is_regular_file(report, ec);
  long long kept = -1, rejected = -1;
  std::string input;
  if (has_report) {
    try {
      std::ifstream in(report);
      const auto json = nlohmann::json::parse(in);
      kept = static_cast<long long>(json.value("deformations", nlohmann::json::array()).size());
      rejected = static_cast<long long>(json.value("rejected", nlohmann::json::array()).size());
      input = json.value("input", std::string());
    } catch (const std::exception& ex) {
      log::warn(report.string() + ": not read for the index (" + ex.what() + ")");
    }
  }
  const std::string png = has_report ? thumbnail(e.run_dir) : std::string();
  const bool has_page = fs::is_regular_file(e.run_dir / "report.html", ec);
  const std::string href = link(out_dir, e.run_dir / (has_page ? "report.html" : "report.json"));
  h << "<tr class=\"run\"><td class=\"l\">";
  if (png.empty()) h << "<span class=\"meta\">" << (has_report ? "(no mesh)" : "") << "</span>";
  else h << "<a href=\"" << esc(href) << "\"><img alt=\"" << esc(e.label) << "\" src=\"data:image/png;base64," << detail::base64(png) << "\"></a>";
  h << "</td><td class=\"l\">";
  if (has_report) h << "<a href=\"" << esc(href) << "\">" << esc(e.label) << "</a>";
  else h << esc(e.label);
  if (!input.empty()) h << "<br><span class=\"meta\">" << esc(input) << "</span>";
  h << "</td><td class=\"l" << (e.status == "failed" ? " failed" : "") << "\">" << esc(e.status);
  if (!e.error.empty()) h << ": " << esc(e.error);
  h << "</td><td>" << (kept >= 0 ? std::to_string(kept) : "") << "</td><td>" << (rejected >= 0 ? std::to_string(rejected) : "")
    << "</td></tr>\n";
  ++result.rows;
  result.with_report += has_report ? 1 : 0;
  result.thumbnails += png.empty() ? 0 : 1;
}

}  // namespace

RunIndexResult writeRunIndex(const fs::path& out_dir, const std::string& title, const std::vector<IndexEntry>& entries) {
  RunIndexResult result;
  result.path = out_dir / "index.html";
  std::size_t failed = 0;
  for (const auto& e : entries) failed += e.status == "failed" ? 1 : 0;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>dingdent: " << esc(title)
    << "</title>\n<style>" << kIndexStyle << "</style>\n</head>\n<body>\n<h1>" << esc(title) << "</h1>\n<p class=\"meta\">"
    << entries.size() << " scan" << (entries.size() == 1 ? "" : "s") << ", " << failed
    << " failed. A thumbnail or a name opens the scan's page (report.html).</p>\n"
       "<table id=\"runs\">\n<tr><th class=\"l\">view</th><th class=\"l\">scan</th><th class=\"l\">status</th>"
       "<th>deformations</th><th>rejected segments</th></tr>\n";
  for (const auto& e : entries) writeRow(h, out_dir, e, result);
  h << "</table>\n</body>\n</html>\n";
  const fs::path tmp = out_dir / ".index.html.tmp";
  detail::writeBinaryFile(tmp, h.str());
  std::error_code ec;
  fs::rename(tmp, result.path, ec);
  if (ec) throw InputError(result.path.string(), "cannot write the index: " + ec.message());
  return result;
}

}  // namespace dingdent::viz
