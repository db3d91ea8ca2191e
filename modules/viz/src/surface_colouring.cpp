// The surface's colourings: s, the signed deviation from the local reference, the segments.
// Each is a point array on the one surface polydata; switching picks the array and the bar's
// lookup table, nothing is rebuilt.
#include <vtkFloatArray.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "dingdent/viz/colors.h"
#include "inspection_scene_impl.h"
#include "scene_props.h"

namespace dingdent::viz {

const char* colouringName(Colouring c) {
  switch (c) {
    case Colouring::S: return "s";
    case Colouring::Deviation: return "deviation";
    case Colouring::Segments: return "segments";
  }
  return "?";
}

Colouring parseColouring(const std::string& name) {
  for (Colouring c : {Colouring::S, Colouring::Deviation, Colouring::Segments})
    if (name == colouringName(c)) return c;
  throw std::invalid_argument("'" + name + "' is not a colouring (s, deviation or segments)");
}

namespace detail {

vtkSmartPointer<vtkLookupTable> deviationLookupTable(double range) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  lut->SetRange(-range, range);
  for (int i = 0; i < 256; ++i) {
    const Rgb c = divergingColor(-1.0 + 2.0 * i / 255.0);
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  const Rgb lo = divergingColor(-1), hi = divergingColor(1);
  lut->SetBelowRangeColor(lo[0], lo[1], lo[2], 1.0);
  lut->SetAboveRangeColor(hi[0], hi[1], hi[2], 1.0);
  lut->UseBelowRangeColorOn();
  lut->UseAboveRangeColorOn();
  lut->Build();
  return lut;
}

// The deviation map's range: the deepest kept deformation (so each shows at full colour and
// the rest of the panel near white), else the 99th percentile of |deviation|, at least 0.02 mm.
double autoDeviationRange(const RunFolder& run) {
  double range = 0.0;
  for (const auto& d : run.deformations)
    if (d.kept) range = std::max(range, std::abs(d.d.depth_mm));
  if (range <= 0.0 && !run.vertex_deviation.empty()) {
    std::vector<float> a;
    a.reserve(run.vertex_deviation.size());
    for (float v : run.vertex_deviation) a.push_back(std::abs(v));
    const std::size_t k = static_cast<std::size_t>(0.99 * static_cast<double>(a.size() - 1));
    std::nth_element(a.begin(), a.begin() + static_cast<long>(k), a.end());
    range = a[k];
  }
  return std::max(range, 0.02);
}

// The point arrays of every colouring the run has, for the drawn vertices (source: the full
// mesh's vertex of each, when a display level of detail is drawn; null: the same vertices).
void addColourArrays(vtkPolyData* poly, const RunFolder& run, const std::vector<std::uint32_t>* source) {
  const vtkIdType n = poly->GetNumberOfPoints();
  auto src = [&](vtkIdType i) { return source ? static_cast<std::size_t>((*source)[static_cast<std::size_t>(i)]) : static_cast<std::size_t>(i); };
  const std::size_t full = run.mesh ? run.mesh->vertices.size() : 0;
  auto floats = [&](const char* name, const std::vector<float>& values) {
    if (values.size() != full || full == 0) return;
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    a->SetName(name);
    a->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i) a->SetValue(i, values[src(i)]);
    poly->GetPointData()->AddArray(a);
  };
  floats("s", run.vertex_s);
  floats("deviation", run.vertex_deviation);
  if (run.vertex_segment.size() == full && full > 0) {
    // Kept deformations' segments in their type's colour, rejected ones grey, the rest pale.
    // A segment the report's boxes did not match (RunFolder::matchSegments) is the one whose
    // vertex box holds the deformation's centroid, kept ones first.
    std::map<int, Rgb> colour;
    for (const auto& d : run.deformations)
      if (d.segment > 0) colour[d.segment] = d.kept ? deformationColor(d.d.type) : rejectedColor();
    std::map<int, std::pair<Eigen::Vector3f, Eigen::Vector3f>> boxes;
    for (std::size_t i = 0; i < full; ++i) {
      const int label = static_cast<int>(std::lround(run.vertex_segment[i]));
      if (label <= 0 || colour.count(label)) continue;
      const Eigen::Vector3f& p = run.mesh->vertices[i];
      auto [it, fresh] = boxes.try_emplace(label, p, p);
      if (!fresh) it->second.first = it->second.first.cwiseMin(p), it->second.second = it->second.second.cwiseMax(p);
    }
    for (const bool kept : {true, false})
      for (const auto& d : run.deformations) {
        if (d.kept != kept || d.segment > 0) continue;
        const Eigen::Vector3f c = d.d.centroid.cast<float>();
        int best = 0;  // the smallest box holding it: a deformation inside a long segment is not all of it
        float best_size = std::numeric_limits<float>::infinity();
        for (const auto& [label, box] : boxes) {
          const float size = (box.second - box.first).norm();
          if (!colour.count(label) && size < best_size && (c.array() >= box.first.array() - 1.0f).all() &&
              (c.array() <= box.second.array() + 1.0f).all())
            best = label, best_size = size;
        }
        if (best > 0) colour[best] = kept ? deformationColor(d.d.type) : rejectedColor();
      }
    auto rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
    rgb->SetName("segments");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(n);
    const Rgb none{0.86, 0.87, 0.89}, unmatched{0.99, 0.75, 0.2};
    for (vtkIdType i = 0; i < n; ++i) {
      const int s = static_cast<int>(std::lround(run.vertex_segment[src(i)]));
      const auto it = colour.find(s);
      const auto b = toBytes(s <= 0 ? none : it == colour.end() ? unmatched : it->second);
      rgb->SetTypedTuple(i, b.data());
    }
    poly->GetPointData()->AddArray(rgb);
  }
}

}  // namespace detail

bool InspectionScene::hasColouring(Colouring c) const {
  return impl_->surface && impl_->surface->GetPointData()->GetArray(colouringName(c)) != nullptr;
}

Colouring InspectionScene::colouring() const { return impl_->colouring; }
double InspectionScene::deviationRange() const { return impl_->deviation_range; }

bool InspectionScene::setColouring(Colouring c) {
  if (!hasColouring(c)) return false;
  auto& m = *impl_->surface_mapper;
  m.SetScalarModeToUsePointFieldData();
  m.SelectColorArray(colouringName(c));
  m.ScalarVisibilityOn();
  vtkScalarBarActor* bar = impl_->bar;
  if (c == Colouring::Segments) {
    m.SetColorModeToDirectScalars();
    m.InterpolateScalarsBeforeMappingOff();
    if (bar) bar->SetVisibility(false);
  } else {
    const bool s = c == Colouring::S;
    auto lut = s ? detail::sLookupTable(impl_->s_top) : detail::deviationLookupTable(impl_->deviation_range);
    m.SetColorModeToMapScalars();
    m.SetLookupTable(lut);
    if (s) m.SetScalarRange(0.0, impl_->s_top);
    else m.SetScalarRange(-impl_->deviation_range, impl_->deviation_range);
    m.InterpolateScalarsBeforeMappingOn();
    if (bar) {
      bar->SetLookupTable(lut);
      bar->SetTitle(s ? impl_->s_bar_title.c_str() : "deviation, mm\n(+ above the reference)");
      bar->SetLabelFormat(s ? "%.3f" : "%+.2f");
      bar->SetVisibility(impl_->shown.count(Layer::Legend) ? visible(Layer::Legend) : true);
    }
  }
  impl_->colouring = c;
  return true;
}

}  // namespace dingdent::viz
