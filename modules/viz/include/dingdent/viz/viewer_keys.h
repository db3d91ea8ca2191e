#pragma once
// `dingdent view`'s keys: one table from key to action, which the viewer dispatches on and
// its help overlay is written from, so what the help says is what the keys do.
#include <string>
#include <vector>

namespace dingdent::viz {

enum class ViewerAction {
  None,
  NextDeformation, PreviousDeformation, Overview,   // the camera flies; Overview also resets it
  ColourS, ColourDeviation, ColourSegments, RawPoints,
  ToggleRejected, ToggleFeatureVoxels, ToggleDeformations, ToggleProfileLine, ToggleLegend, ToggleSurface,
  Snapshot, ToggleHelp,
};

struct ViewerKey {
  std::string key;  // VTK key symbol: "n", "1", ...
  ViewerAction action;
  std::string help;  // one line for the help overlay
};

// Every key, in the help's order.
const std::vector<ViewerKey>& viewerKeys();
// The action of a key symbol; None for keys the viewer leaves to PCL (q, r, +, -, ...).
ViewerAction viewerAction(const std::string& key);
// The help overlay's text: a line per key, then how to pick a point.
std::string viewerHelp();

}  // namespace dingdent::viz
