#include "dingdent/viz/display.h"

#include <X11/Xlib.h>

#include <cstdlib>

#include "dingdent/common/error.h"

namespace dingdent::viz {
namespace {
// Xlib's default error handler exits the process; ours only notes the error.
int quietXError(Display*, XErrorEvent*) { return 0; }
}  // namespace

DisplayStatus probeDisplay() {
  DisplayStatus status;
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name) {
    status.problem = "DISPLAY is not set";
    return status;
  }
  XErrorHandler previous = XSetErrorHandler(quietXError);
  Display* dpy = XOpenDisplay(name);
  if (!dpy) {
    XSetErrorHandler(previous);
    status.problem = std::string("cannot connect to the X display ") + name;
    return status;
  }
  int opcode = 0, event = 0, error = 0;
  const bool glx = XQueryExtension(dpy, "GLX", &opcode, &event, &error);
  XCloseDisplay(dpy);
  XSetErrorHandler(previous);
  if (!glx) {
    status.problem = std::string("the X display ") + name + " has no OpenGL (GLX)";
    return status;
  }
  status.usable = true;
  return status;
}

void requireDisplay(const std::string& what) {
  const DisplayStatus status = probeDisplay();
  if (!status.usable)
    throw InputError(what, "no display to render on (" + status.problem +
                               "); on a machine without a screen run it under a virtual one: xvfb-run -a dingdent ...");
}

}  // namespace dingdent::viz
