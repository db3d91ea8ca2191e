#include "chart_png.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vtkAutoInit.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

#include <chrono>
#include <string>
#include <thread>

#include "dingdent/viz/display.h"

// VTK's rendering back ends register their classes (the OpenGL render window, the 2D context
// device charts draw with, text) when these modules are initialised. Without this, a program
// that does not happen to load them through another library (PCL's visualization, which the
// app links and a test of the charts alone does not) gets no context device, and VTK fails.
VTK_MODULE_INIT(vtkRenderingOpenGL2);
VTK_MODULE_INIT(vtkRenderingContextOpenGL2);
VTK_MODULE_INIT(vtkRenderingFreeType);
VTK_MODULE_INIT(vtkInteractionStyle);

namespace dingdent::experiment {
namespace fs = std::filesystem;

namespace {
void renderHere(const fs::path& png, int width, int height, const std::function<void(vtkChartXY&)>& draw) {
  vtkNew<vtkContextView> view;
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(width, height);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  draw(*chart);
  view->GetRenderWindow()->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(view->GetRenderWindow());
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
}
}  // namespace

PlotOutcome renderChartPng(const fs::path& png, int width, int height, double time_limit_s,
                           const std::function<void(vtkChartXY& chart)>& draw) {
  PlotOutcome outcome;
  const viz::DisplayStatus display = viz::probeDisplay();
  if (!display.usable) {
    outcome.problem = "no display for VTK's offscreen rendering (" + display.problem + "); run under `xvfb-run -a` for the plot";
    return outcome;
  }
  std::error_code ec;
  fs::remove(png, ec);
  const pid_t pid = fork();
  if (pid < 0) {
    outcome.problem = "cannot fork the plotting process";
    return outcome;
  }
  if (pid == 0) {
    try {
      renderHere(png, width, height, draw);
    } catch (...) {
      _exit(1);
    }
    _exit(0);
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > time_limit_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      outcome.problem = "VTK did not finish rendering within the time limit";
      return outcome;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    outcome.problem = WIFSIGNALED(status) ? "VTK's renderer crashed (signal " + std::to_string(WTERMSIG(status)) + ")"
                                          : "VTK's renderer failed";
    return outcome;
  }
  if (!fs::exists(png, ec) || fs::file_size(png, ec) == 0) {
    outcome.problem = "VTK wrote no image";
    return outcome;
  }
  outcome.written = true;
  return outcome;
}

}  // namespace dingdent::experiment
