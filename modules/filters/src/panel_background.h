#pragma once
// Which side the scanner stood on, read off a background behind the panel, for a scan that
// does not say where its scanner was. Internal to the filters module (used by PanelSelection).
//
// Why it is evidence: a scanner sees a wall, a fixture's back plate or a floor behind a panel
// only from the panel's side of it (from the other side the background itself would hide the
// panel). So when one surface lies wholly on one side of the largest surface's plane, at least
// max_gap from it everywhere, and the largest one shows beyond its outline on at least 2 of 4
// sides (seen along that plane's normal), the largest one is a background, the nearer one is
// the panel, and the scanner stood on the panel's side: its outside faces away from the
// background. A neighbouring panel across a seam is nearer than max_gap and straddles the
// plane; a mug on a table touches it: neither is read as being in front of a background.
#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <vector>

#include "dingdent/filters/panel_selection.h"
#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters::detail {

struct BackgroundCue {
  std::size_t front = 0;                                    // the component in front: the panel
  std::size_t background = 0;                               // the component behind it
  int sides = 0;                                            // of 4, where the background shows around it
  Eigen::Vector3f scanner_side = Eigen::Vector3f::Zero();   // a point on the panel's side, along the background's normal
};

// The panel and its background, if the largest component and another one (with at least
// front_share of its points) are such a pair; of several, the pair with the largest other one.
std::optional<BackgroundCue> backgroundBehind(const Cloud& cloud, const std::vector<int>& label,
                                              const std::vector<PanelComponent>& parts, double front_share, double max_gap);

}  // namespace dingdent::filters::detail
