#pragma once
// The histogram of the analysis metric at the analysis level with the chosen threshold
// marked (the chapter's figures 13-14), as PNG through VTK's charts. Bins below the
// threshold are blue, the feature bins red, the threshold a vertical line. Needs a display
// (see display.h).
#include <filesystem>
#include <string>

#include "dingdent/viz/run_folder.h"

namespace dingdent::viz {

class HistogramPlot {
public:
  void setAnalysis(const AnalysisSummary& analysis) { analysis_ = analysis; }
  void setSize(int width, int height) { width_ = width, height_ = height; }
  void setLogScale(bool log) { log_ = log; }

  std::string renderPng() const;  // PNG file bytes; InputError without a display
  void render(const std::filesystem::path& png) const;

private:
  AnalysisSummary analysis_;
  int width_ = 1200, height_ = 600;
  bool log_ = false;
};

}  // namespace dingdent::viz
