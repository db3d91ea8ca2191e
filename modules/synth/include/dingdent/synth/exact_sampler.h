#pragma once
// Noise-free sampling for the artificial cases: the panel's height field on a regular x-y
// grid, each vertex exactly on the surface, with its true normal.
#include "dingdent/synth/panel_surface.h"
#include "dingdent/synth/range_grid.h"

namespace dingdent::synth {

class ExactSampler {
public:
  void setSpacing(double spacing_mm) { spacing_mm_ = spacing_mm; }
  double spacing() const { return spacing_mm_; }

  // Grid over the outline's bounding box; cells off the sheet (outside, in cut-outs) are
  // invalid. footprint_per_mm is 0 (no scanner), origin is left at zero.
  RangeGrid sample(const PanelSurface& surface) const;

private:
  double spacing_mm_ = 1.0;
};

}  // namespace dingdent::synth
