#include "dingdent/viz/viewer_keys.h"

namespace dingdent::viz {

const std::vector<ViewerKey>& viewerKeys() {
  // Letters PCL's own interactor uses for something that would fight these (p, w, s: the
  // surface representation; j, c: its screenshot and camera print; f, r, e, q, o, u, g) are
  // avoided; r (PCL's reset) and q (quit) keep working beside them.
  static const std::vector<ViewerKey> keys = {
      {"n", ViewerAction::NextDeformation, "next deformation (the camera flies to it)"},
      {"b", ViewerAction::PreviousDeformation, "previous deformation"},
      {"z", ViewerAction::Overview, "reset: the whole panel, as the snapshot"},
      {"1", ViewerAction::ColourS, "colour by s"},
      {"2", ViewerAction::ColourDeviation, "colour by deviation (mm, + above)"},
      {"3", ViewerAction::ColourSegments, "colour by segment"},
      {"i", ViewerAction::RawPoints, "raw input points instead of the surface"},
      {"k", ViewerAction::ToggleRejected, "rejected segments on / off"},
      {"v", ViewerAction::ToggleFeatureVoxels, "feature voxels on / off"},
      {"d", ViewerAction::ToggleDeformations, "deformations (kept) on / off"},
      {"l", ViewerAction::ToggleProfileLine, "profile line on / off"},
      {"y", ViewerAction::ToggleLegend, "colour bar + legend on / off"},
      {"m", ViewerAction::ToggleSurface, "surface on / off"},
      {"t", ViewerAction::Snapshot, "snapshot of the window to RUN_DIR/view-N.png"},
      {"h", ViewerAction::ToggleHelp, "this help on / off"},
  };
  return keys;
}

ViewerAction viewerAction(const std::string& key) {
  for (const auto& k : viewerKeys())
    if (k.key == key) return k.action;
  return ViewerAction::None;
}

std::string viewerHelp() {
  std::string text = "keys (h hides this)\n";
  for (const auto& k : viewerKeys()) text += k.key + "   " + k.help + "\n";
  text += "shift+click  print the point: position, s, deviation\nq   quit";
  return text;
}

}  // namespace dingdent::viz
