#include "quiet_libraries.h"

#include <pcl/console/print.h>
#include <vtkObject.h>

namespace dingdent::io::detail {

QuietLibraries::QuietLibraries()
    : pcl_level_(static_cast<int>(pcl::console::getVerbosityLevel())),
      vtk_warnings_(vtkObject::GetGlobalWarningDisplay()) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  vtkObject::GlobalWarningDisplayOff();
}

QuietLibraries::~QuietLibraries() {
  pcl::console::setVerbosityLevel(static_cast<pcl::console::VERBOSITY_LEVEL>(pcl_level_));
  vtkObject::SetGlobalWarningDisplay(vtk_warnings_);
}

}  // namespace dingdent::io::detail
