#pragma once
// Is there an X display VTK can render on? Checked before any VTK window exists, because
// VTK aborts the process when it cannot open the display.
#include <string>

namespace dingdent::viz {

struct DisplayStatus {
  bool usable = false;
  std::string problem;  // why not, for messages: "DISPLAY is not set", "cannot open display :5", ...
};

// Usable when DISPLAY is set, an X connection to it succeeds and the server has GLX.
DisplayStatus probeDisplay();

// Throws dingdent::InputError(what, "no display: ...; run it under `xvfb-run -a ...`") when
// probeDisplay() fails.
void requireDisplay(const std::string& what);

}  // namespace dingdent::viz
