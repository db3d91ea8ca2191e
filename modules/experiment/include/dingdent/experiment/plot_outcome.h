#pragma once
// What became of a chart rendered to PNG (SweepPlot, ReliabilityPlot).
#include <string>

namespace dingdent::experiment {

struct PlotOutcome {
  bool written = false;
  std::string problem;  // why not
};

}  // namespace dingdent::experiment
