#include "dingdent/io/quiet_libraries.h"

#include <pcl/console/print.h>
#include <vtkObject.h>

#include <mutex>

namespace dingdent::io {
namespace {
// The settings are process-wide: with readers on several threads, the first one in saves
// them and the last one out restores them.
std::mutex g_mutex;
int g_depth = 0;
int g_saved_pcl = 0;
int g_saved_vtk = 0;
}  // namespace

QuietLibraries::QuietLibraries() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_depth++ == 0) {
    g_saved_pcl = static_cast<int>(pcl::console::getVerbosityLevel());
    g_saved_vtk = vtkObject::GetGlobalWarningDisplay();
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    vtkObject::GlobalWarningDisplayOff();
  }
}

QuietLibraries::~QuietLibraries() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_depth == 0) {
    pcl::console::setVerbosityLevel(static_cast<pcl::console::VERBOSITY_LEVEL>(g_saved_pcl));
    vtkObject::SetGlobalWarningDisplay(g_saved_vtk);
  }
}

}  // namespace dingdent::io
