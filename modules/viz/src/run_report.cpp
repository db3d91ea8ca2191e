#include "dingdent/viz/run_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "base64.h"
#include "html_escape.h"
#include "view3d_section.h"
#include "vtk_png.h"
#include "dingdent/common/error.h"
#include "dingdent/common/format.h"
#include "dingdent/common/log.h"
#include "dingdent/viz/colors.h"
#include "dingdent/viz/display.h"
#include "dingdent/viz/height_profile.h"
#include "dingdent/viz/histogram_plot.h"
#include "dingdent/viz/profile_plot.h"
#include "dingdent/viz/run_folder.h"
#include "dingdent/viz/run_thumbnail.h"
#include "dingdent/viz/snapshot.h"
#include "dingdent/viz/virtual_display.h"

namespace dingdent::viz {
namespace fs = std::filesystem;
namespace {

std::string esc(const std::string& s) { return detail::htmlEscape(s); }

std::string vec(const Eigen::Vector3d& v, int digits = 1) {
  return fixed(v.x(), digits) + ", " + fixed(v.y(), digits) + ", " + fixed(v.z(), digits);
}

std::string img(const std::string& png, const std::string& alt, const std::string& cls) {
  if (png.empty()) return "";
  return "<img class=\"" + cls + "\" alt=\"" + esc(alt) + "\" src=\"data:image/png;base64," + detail::base64(png) + "\">";
}

const char* kStyle = R"(
body{font-family:"DejaVu Sans",Arial,sans-serif;margin:24px auto;max-width:1280px;color:#1b1d22;background:#fafbfc;line-height:1.4}
h1{font-size:24px;margin:0 0 4px}h2{font-size:19px;margin:28px 0 8px;border-bottom:2px solid #d8dce3;padding-bottom:4px}
.meta{color:#555b66;font-size:14px}.note{background:#fff6dc;border:1px solid #e8c55c;padding:10px 14px;border-radius:6px;margin:14px 0}
.note code{background:#fbeec0}code{font-family:"DejaVu Sans Mono",monospace;font-size:13px}
table{border-collapse:collapse;width:100%;font-size:14px;background:#fff}th,td{border:1px solid #d8dce3;padding:5px 8px;text-align:right}
th{background:#eef1f5}td.l,th.l{text-align:left}img.full{width:100%;border:1px solid #d8dce3;border-radius:4px;background:#fff}
.card{display:flex;flex-wrap:wrap;gap:12px;margin:14px 0;padding:12px;background:#fff;border:1px solid #d8dce3;border-radius:6px}
.card h3{width:100%;margin:0;font-size:16px}.card img{width:calc(50% - 6px);min-width:320px;border:1px solid #e3e6eb}
.swatch{display:inline-block;width:12px;height:12px;border-radius:2px;margin-right:6px;vertical-align:-1px}
.bar{background:#5b7bd5;height:10px;border-radius:2px}
)";


// The pictures of the page (PNG bytes; empty when not drawn) and what kept any from being drawn.
struct Images {
  bool render = false;
  std::string note;
  std::string overview, deviation, histogram;  // deviation: the overview coloured by it
  std::vector<std::string> closeups, profiles;  // one per deformation (kept ones only)
  std::vector<std::string> problems;
};

// Whether images can be drawn: only when a display is really there (a virtual one started
// when asked); else why not, in images.note.
std::unique_ptr<VirtualDisplay> openDisplay(const RunReportOptions& options, Images& images) {
  std::unique_ptr<VirtualDisplay> virtual_display;
  if (options.images == RunReportOptions::Images::Skip) {
    images.note = "images were not asked for";
    return virtual_display;
  }
  DisplayStatus status = probeDisplay();
  if (!status.usable && options.start_virtual_display) {
    virtual_display = std::make_unique<VirtualDisplay>();
    if (virtual_display->start()) status = probeDisplay();
    else status.problem += "; " + virtual_display->problem();
  }
  if (status.usable) {
    images.render = true;
  } else {
    if (options.images == RunReportOptions::Images::Require) requireDisplay("report.html");
    images.note = "no display (" + status.problem + ")";
  }
  return virtual_display;
}

void renderImages(const std::shared_ptr<RunFolder>& run, Images& images) {
  images.closeups.assign(run->deformations.size(), std::string());
  images.profiles.assign(run->deformations.size(), std::string());
  if (!images.render) return;
  std::string& overview = images.overview;
  std::string& histogram = images.histogram;
  std::vector<std::string>& closeups = images.closeups;
  std::vector<std::string>& profiles = images.profiles;
  std::vector<std::string>& problems = images.problems;
  try {
    SnapshotRenderer snap;
    snap.setInputRun(run);
    snap.setSize(1600, 1000);
    overview = snap.renderPng();
    if (!run->vertex_deviation.empty()) {
      snap.setColouring(Colouring::Deviation);
      images.deviation = snap.renderPng();
      snap.setColouring(Colouring::S);
    }
    snap.setSize(900, 640);
    for (std::size_t i = 0; i < run->deformations.size(); ++i) {
      if (!run->deformations[i].kept) continue;
      snap.setDeformation(run->deformations[i].d.id);
      closeups[i] = snap.renderPng();
    }
  } catch (const std::exception& e) {
    problems.push_back(std::string("snapshots: ") + e.what());
  }
  try {
    if (run->analysis && !run->analysis->histogram_counts.empty()) {
      HistogramPlot plot;
      plot.setAnalysis(*run->analysis);
      plot.setSize(1200, 560);
      histogram = plot.renderPng();
    }
  } catch (const std::exception& e) {
    problems.push_back(std::string("histogram: ") + e.what());
  }
  if (run->mesh) {
    for (std::size_t i = 0; i < run->deformations.size(); ++i) {
      if (!run->deformations[i].kept) continue;
      try {
        HeightProfile hp;
        hp.setInputMesh(run->mesh);
        hp.setDeformation(run->deformations[i].d);
        HeightProfileResult r;
        hp.compute(r);
        ProfilePlot plot;
        plot.setProfile(r);
        plot.setDeformation(run->deformations[i].d);
        plot.setSize(900, 640);
        profiles[i] = plot.renderPng();
      } catch (const std::exception& e) {
        problems.push_back("profile of #" + std::to_string(run->deformations[i].d.id) + ": " + e.what());
      }
    }
  }
}

void writeHeading(std::ostringstream& h, const RunFolder& run) {
  const auto& rep = run.report;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>dingdent: " << esc(run.inputName())
    << "</title>\n<style>" << kStyle << detail::view3dStyle() << "</style>\n</head>\n<body>\n";
  h << "<h1>" << esc(run.inputName()) << ": " << run.keptCount() << " deformation" << (run.keptCount() == 1 ? "" : "s")
    << " found</h1>\n<p class=\"meta\">input <code>" << esc(rep.value("input", std::string())) << "</code>";
  if (rep.contains("operator"))
    h << " &middot; size range " << fixed(rep["operator"].value("min_size_mm", 0.0), 1) << "&ndash;"
      << fixed(rep["operator"].value("max_size_mm", 0.0), 1) << " mm";
  if (rep.contains("viewpoint") && rep["viewpoint"].is_array() && rep["viewpoint"].size() == 3)
    h << " &middot; outside faces the viewpoint (" << fixed(rep["viewpoint"][0].get<double>(), 0) << ", "
      << fixed(rep["viewpoint"][1].get<double>(), 0) << ", " << fixed(rep["viewpoint"][2].get<double>(), 0) << ") from "
      << esc(rep.value("viewpoint_source", std::string()));
  h << " &middot; chain <code>" << esc(rep.value("chain", std::string())) << "</code> &middot; units "
    << esc(rep.value("units", std::string("mm"))) << "</p>\n";
}

void writeImagesNote(std::ostringstream& h, const fs::path& run_dir, const RunReportOptions& options, const Images& images) {
  if (images.render && images.problems.empty()) return;
  h << "<div class=\"note\" id=\"images-skipped\"><b>Images were skipped</b>";
  if (!images.note.empty()) h << ": " << esc(images.note);
  for (const auto& p : images.problems) h << "<br>" << esc(p);
  std::string hint = options.regenerate_hint;
  const auto pos = hint.find("RUN_DIR");
  if (pos != std::string::npos) hint.replace(pos, 7, run_dir.string());
  h << ".<br>To get them, on a machine without a screen: <code>" << esc(hint)
    << "</code> (rewrites this page with its images), or <code>xvfb-run -a dingdent snapshot " << esc(run_dir.string())
    << " --output overview.png</code> for one picture, or run again with <code>dingdent run ... --html-images</code>, "
       "which starts a virtual display itself when Xvfb is installed.</div>\n";
}

void writeOverviewAndThreshold(std::ostringstream& h, const RunFolder& run, const Images& images) {
  const std::string& overview = images.overview;
  const std::string& histogram = images.histogram;
  h << "<h2>Overview</h2>\n";
  if (!overview.empty())
    h << img(overview, "the whole panel, coloured by s, with the deformations boxed", "full") << "\n";
  h << "<p class=\"meta\">Surface coloured by the octree metric s (blue: smooth, red: at twice the threshold and above). "
       "<span class=\"swatch\" style=\"background:"
    << toHex(deformationColor(report::DeformationType::Dent)) << "\"></span>dent <span class=\"swatch\" style=\"background:"
    << toHex(deformationColor(report::DeformationType::Ding)) << "\"></span>ding <span class=\"swatch\" style=\"background:"
    << toHex(rejectedColor()) << "\"></span>rejected segment; thin dark boxes: feature voxels (s &ge; threshold).</p>\n";
  if (!images.deviation.empty())
    h << img(images.deviation, "the whole panel coloured by its deviation from the local reference", "full") << "\n"
      << "<p class=\"meta\">Deviation map: each point's height above (red) or below (blue) its local reference surface, "
         "mm, zero white, the range from the deepest deformation found.</p>\n";

  h << "<h2>Threshold</h2>\n";
  if (run.analysis) {
    const auto& a = *run.analysis;
    h << "<p>Octree level " << a.level << " (cell " << fixed(a.cell_size_mm, 2) << " mm), " << a.nodes << " nodes; feature nodes: "
      << esc(a.metric) << " &ge; " << fixed(a.threshold, 4) << " (" << esc(a.threshold_method) << ", bin " << a.threshold_bin
      << " of 256): " << a.feature_nodes << " nodes.</p>\n";
    if (!histogram.empty()) h << img(histogram, "histogram of s with the threshold", "full") << "\n";
  } else {
    h << "<p>The chain had no analysis.octree stage.</p>\n";
  }
}

void writeDeformations(std::ostringstream& h, const RunFolder& run, const Images& images) {
  const std::vector<std::string>& closeups = images.closeups;
  const std::vector<std::string>& profiles = images.profiles;
  h << "<h2>Deformations</h2>\n";
  if (run.keptCount() == 0) {
    h << "<p>None of the size asked for.</p>\n";
  } else {
    h << "<table id=\"deformations\">\n<tr><th>id</th><th class=\"l\">type</th><th>certainty</th><th>width mm</th><th>height mm</th>"
         "<th>depth mm</th><th>area mm&sup2;</th><th class=\"l\">position (centroid, mm)</th><th class=\"l\">normal</th></tr>\n";
    for (const auto& item : run.deformations) {
      if (!item.kept) continue;
      const auto& d = item.d;
      h << "<tr id=\"deformation-" << d.id << "\" data-marker=\"" << detail::markerKey(item) << "\"><td><a href=\"#card-" << d.id << "\">" << d.id << "</a></td><td class=\"l\">"
        << "<span class=\"swatch\" style=\"background:" << toHex(deformationColor(d.type)) << "\"></span>" << report::toString(d.type)
        << "</td><td>" << fixed(d.certainty, 3) << "</td><td>" << fixed(d.width_mm, 2) << "</td><td>" << fixed(d.height_mm, 2)
        << "</td><td>" << fixed(d.depth_mm, 2) << "</td><td>" << fixed(d.area_mm2, 1) << "</td><td class=\"l\">" << vec(d.centroid)
        << "</td><td class=\"l\">" << vec(d.normal, 3) << "</td></tr>\n";
    }
    h << "</table>\n";
    for (std::size_t i = 0; i < run.deformations.size(); ++i) {
      const auto& item = run.deformations[i];
      if (!item.kept) continue;
      const auto& d = item.d;
      h << "<div class=\"card\" id=\"card-" << d.id << "\"><h3>#" << d.id << " " << report::toString(d.type) << ", certainty "
        << fixed(d.certainty, 3) << ": " << fixed(d.width_mm, 1) << " &times; " << fixed(d.height_mm, 1) << " mm, depth "
        << fixed(d.depth_mm, 2) << " mm at (" << vec(d.centroid) << ")</h3>\n";
      h << img(closeups[i], "close-up of deformation " + std::to_string(d.id), "closeup") << "\n";
      h << img(profiles[i], "height profile of deformation " + std::to_string(d.id), "profile") << "\n";
      if (closeups[i].empty() && profiles[i].empty()) h << "<p class=\"meta\">(images skipped)</p>\n";
      h << "</div>\n";
    }
  }
}

void writeRejected(std::ostringstream& h, const RunFolder& run) {
  h << "<h2>Rejected segments</h2>\n";
  const std::size_t rejected = run.deformations.size() - run.keptCount();
  if (rejected == 0) {
    h << "<p>None: every segment passed the bounds.</p>\n";
  } else {
    h << "<table id=\"rejected\">\n<tr><th>segment</th><th class=\"l\">reason</th><th class=\"l\">would be</th><th>certainty</th>"
         "<th>width mm</th><th>depth mm</th><th>area mm&sup2;</th><th class=\"l\">position (mm)</th></tr>\n";
    for (const auto& item : run.deformations) {
      if (item.kept) continue;
      const auto& d = item.d;
      h << "<tr id=\"rejected-" << d.id << "\" data-marker=\"" << detail::markerKey(item) << "\"><td>" << d.id
        << "</td><td class=\"l\">" << esc(d.reason) << "</td><td class=\"l\">" << report::toString(d.type)
        << "</td><td>" << fixed(d.certainty, 3) << "</td><td>" << fixed(d.width_mm, 2) << "</td><td>" << fixed(d.depth_mm, 2)
        << "</td><td>" << fixed(d.area_mm2, 1) << "</td><td class=\"l\">" << vec(d.centroid) << "</td></tr>\n";
    }
    h << "</table>\n";
  }
}

void writeStages(std::ostringstream& h, const nlohmann::json& rep) {
  h << "<h2>Stages</h2>\n<table id=\"stages\">\n<tr><th class=\"l\">stage</th><th>ms</th><th class=\"l\"></th>"
       "<th class=\"l\">in &rarr; out</th><th class=\"l\">measured</th></tr>\n";
  double total_ms = 0.0, max_ms = 0.0;
  if (rep.contains("stages") && rep["stages"].is_array()) {
    for (const auto& s : rep["stages"]) {
      const double ms = s.value("ms", 0.0);
      total_ms += ms;
      max_ms = std::max(max_ms, ms);
    }
    for (const auto& s : rep["stages"]) {
      const double ms = s.value("ms", 0.0);
      std::string measured;
      for (const auto& [key, value] : s.items()) {
        if (key == "name" || key == "ms" || key == "in" || key == "out" || key == "histogram") continue;
        std::string text = value.dump();
        if (text.size() > 80) text = text.substr(0, 77) + "...";
        measured += (measured.empty() ? "" : ", ") + key + ": " + text;
      }
      h << "<tr><td class=\"l\">" << esc(s.value("name", std::string("?"))) << "</td><td>" << fixed(ms, 1)
        << "</td><td class=\"l\" style=\"width:120px\"><div class=\"bar\" style=\"width:"
        << fixed(max_ms > 0 ? 100.0 * ms / max_ms : 0.0, 0) << "%\"></div></td><td class=\"l\">"
        << esc(s.value("in", std::string())) << " &rarr; " << esc(s.value("out", std::string())) << "</td><td class=\"l\">"
        << esc(measured) << "</td></tr>\n";
    }
  }
  h << "<tr><th class=\"l\">total</th><th>" << fixed(total_ms, 1) << "</th><th></th><th></th><th></th></tr>\n</table>\n";
}

void writePage(const fs::path& path, const std::string& page) {
  const fs::path tmp = path.parent_path() / ".report.html.tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << page;
    out.close();
    if (!out) throw InputError(path.string(), "cannot write the page");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path.string(), "cannot write the page: " + ec.message());
}

// RUN_DIR/thumbnail.png for index.html (batch and experiment): drawn without a display.
void writeThumbnail(const RunFolder& run) {
  try {
    const std::string png = runThumbnailPng(run);
    if (png.empty()) return;
    const fs::path tmp = run.dir / ".thumbnail.png.tmp";
    detail::writeBinaryFile(tmp, png);
    fs::rename(tmp, run.dir / "thumbnail.png");
  } catch (const std::exception& e) {
    log::warn(std::string("thumbnail.png not written: ") + e.what());
  }
}

}  // namespace

RunReportResult writeRunReport(const fs::path& run_dir, const RunReportOptions& options) {
  auto run = std::make_shared<RunFolder>(loadRunFolder(run_dir));
  RunReportResult result;
  result.path = run_dir / "report.html";
  Images images;
  auto virtual_display = openDisplay(options, images);
  renderImages(run, images);
  if (virtual_display) virtual_display->stop();
  result.images = images.render && images.problems.empty();

  std::ostringstream h;
  writeHeading(h, *run);
  writeImagesNote(h, run_dir, options, images);
  const detail::View3dSummary view3d = detail::writeView3d(h, *run);
  result.view3d = view3d.shown;
  result.view3d_note = view3d.note;
  result.view3d_triangles = view3d.triangles;
  writeOverviewAndThreshold(h, *run, images);
  writeDeformations(h, *run, images);
  writeRejected(h, *run);
  writeStages(h, run->report);
  h << "<p class=\"meta\">Written by dingdent from " << esc((run_dir / "report.json").string())
    << ". Everything on this page is in this one file.</p>\n</body>\n</html>\n";
  writePage(result.path, h.str());
  result.bytes = static_cast<std::size_t>(h.tellp());
  writeThumbnail(*run);
  if (!images.render) result.note = images.note;
  else if (!images.problems.empty()) result.note = images.problems.front();
  return result;
}

void writeRunReportAfterRun(const fs::path& run_dir, bool start_virtual_display) {
  try {
    RunReportOptions options;
    options.start_virtual_display = start_virtual_display;
    const RunReportResult r = writeRunReport(run_dir, options);
    if (r.images)
      log::info("inspection page: " + r.path.string());
    else
      log::info("inspection page: " + r.path.string() + " without images (" + r.note +
                "); add them with: xvfb-run -a dingdent snapshot " + run_dir.string() + " --html");
  } catch (const std::exception& e) {
    log::warn(std::string("report.html not written: ") + e.what());
  }
}

}  // namespace dingdent::viz
