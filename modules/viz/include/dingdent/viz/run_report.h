#pragma once
// RUN_DIR/report.html: one self-contained page per run (images embedded as base64 PNG, no
// outside references): overview snapshot, histogram of the metric with its threshold, a
// table of the deformations each with its close-up and height profile, the rejected
// segments with their reasons, the stage timings; and an interactive 3D view (three.js,
// inlined) of the mesh reduced for display, markers linked both ways with the tables' rows.
// Beside it, RUN_DIR/thumbnail.png (drawn without a display) for index.html.
//
// Images need a display. Without one the page is still written, at once, and says the images
// were skipped and how to get them; with start_virtual_display a private Xvfb is started for
// the images when Xvfb is installed. Nothing here waits on a display that is not there.
#include <filesystem>
#include <string>

namespace dingdent::viz {

struct RunReportOptions {
  enum class Images {
    Auto,     // render when a display is usable, else skip them (with a note on the page)
    Require,  // render; no display is an InputError
    Skip,     // never render
  };
  Images images = Images::Auto;
  bool start_virtual_display = false;  // no display: start Xvfb for the images if installed
  // The command a reader should run to fill in skipped images (shown on the page).
  std::string regenerate_hint = "xvfb-run -a dingdent snapshot RUN_DIR --html";
};

struct RunReportResult {
  std::filesystem::path path;   // RUN_DIR/report.html
  bool images = false;          // the page has its images
  std::string note;             // why not, when it has not
  bool view3d = false;          // the page has its interactive 3D view
  std::string view3d_note;      // why not, when it has not
  std::size_t view3d_triangles = 0;
  std::size_t bytes = 0;        // of the page
};

// Throws InputError when RUN_DIR is not a run folder (or, with Images::Require, when there
// is no display).
RunReportResult writeRunReport(const std::filesystem::path& run_dir, const RunReportOptions& options = {});

// What `dingdent run` calls after a successful run: the page with images when a display is
// usable (or, with start_virtual_display, Xvfb can be started), else without them. Never
// throws and never fails the run: a problem is one warning line; success one info line.
void writeRunReportAfterRun(const std::filesystem::path& run_dir, bool start_virtual_display);

}  // namespace dingdent::viz
