#pragma once
// The one way this module writes a chart to PNG: a vtkChartXY in an offscreen vtkContextView
// (white background), filled by the caller, grabbed with vtkWindowToImageFilter and written
// with vtkPNGWriter, all in a forked child process with a time limit. Without a usable display
// VTK may abort or hang; then, or when the child crashes, fails, overruns or writes nothing,
// the outcome says why and the caller's process is untouched.
#include <filesystem>
#include <functional>

#include "dingdent/experiment/plot_outcome.h"

class vtkChartXY;

namespace dingdent::experiment {

// `draw` runs in the child (an exception from it fails the plot). An existing `png` is
// removed first, so a stale image never passes for a new one.
PlotOutcome renderChartPng(const std::filesystem::path& png, int width, int height, double time_limit_s,
                           const std::function<void(vtkChartXY& chart)>& draw);

}  // namespace dingdent::experiment
