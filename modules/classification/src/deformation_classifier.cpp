#include "dingdent/classification/deformation_classifier.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <tuple>

#include "dingdent/common/error.h"
#include "footprint_extents.h"
#include "region_scratch.h"

namespace dingdent::classification {

report::Deformation SegmentMeasurement::toDeformation(CertaintyMethod method) const {
  report::Deformation d;
  d.id = id;
  d.type = method == CertaintyMethod::PointCount ? point_count_type : weighted_type;
  d.certainty = method == CertaintyMethod::PointCount ? point_count_certainty : weighted_certainty;
  d.centroid = centroid;
  d.normal = plane.normal;
  d.area_mm2 = area_mm2;
  d.depth_mm = reportedDepth();
  d.width_mm = reportedWidth();
  d.height_mm = reportedHeight();
  d.bbox_min = bbox_min;
  d.bbox_max = bbox_max;
  d.reason = problem;
  return d;
}

void DeformationClassifier::compute(std::vector<SegmentMeasurement>& out) const {
  if (!mesh_) throw InputError("classification", "no mesh");
  if (!segments_) throw InputError("classification", "no segments");
  out.clear();
  const auto& segments = segments_->segments;
  std::vector<std::vector<SegmentMeasurement>> per_segment(segments.size());
  geometry::VertexAdjacency built;
  const bool shared = adjacency_ && adjacency_->start.size() == mesh_->vertices.size() + 1;
  if (method_ == CertaintyMethod::Weighted && !segments.empty() && !shared) built = geometry::buildVertexAdjacency(*mesh_);
  const geometry::VertexAdjacency& adjacency = shared ? *adjacency_ : built;
#pragma omp parallel
  {
    RegionScratch scratch(method_ == CertaintyMethod::Weighted ? mesh_->vertices.size() : 0);
#pragma omp for schedule(dynamic, 1)
    for (long i = 0; i < static_cast<long>(segments.size()); ++i) {
      const auto& segment = segments[static_cast<std::size_t>(i)];
      auto& mine = per_segment[static_cast<std::size_t>(i)];
      if (method_ == CertaintyMethod::Weighted) mine = measureRegions(segment, adjacency, scratch);
      else mine.push_back(measureWhole(segment));
    }
  }
  for (auto& list : per_segment)
    for (auto& m : list) {
      m.id = static_cast<int>(out.size()) + 1;
      out.push_back(std::move(m));
    }
}

namespace {
// The slot of mesh vertex v in the segment's ascending vertex list.
std::size_t slotIn(const segmentation::Segment& segment, int v) {
  return static_cast<std::size_t>(std::lower_bound(segment.vertices.begin(), segment.vertices.end(),
                                                   static_cast<std::uint32_t>(v)) - segment.vertices.begin());
}

// Size and box first: even a segment that cannot be classified is reported with them. Fills
// each vertex's share of the triangle area (a third of each of its triangles') and returns the
// sum of the wound face normals: the outside the reference is oriented toward.
Eigen::Vector3d measureExtent(const geometry::TriangleMesh& mesh, const segmentation::Segment& segment,
                              std::vector<double>& vertex_area, SegmentMeasurement& m) {
  Eigen::Vector3d outside = Eigen::Vector3d::Zero();
  vertex_area.assign(segment.vertices.size(), 0.0);
  for (std::uint32_t t : segment.triangles) {
    const Eigen::Vector3f n = mesh.faceNormalScaled(t);  // wound toward the outside; |n| = 2 area
    outside += n.cast<double>();
    const double area = 0.5 * n.norm();
    m.area_mm2 += area;
    for (int k = 0; k < 3; ++k) vertex_area[slotIn(segment, mesh.triangles[t][k])] += area / 3.0;
  }
  m.bbox_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  m.bbox_max = -m.bbox_min;
  for (std::uint32_t v : segment.vertices) {
    m.bbox_min = m.bbox_min.cwiseMin(mesh.vertices[v].cast<double>());
    m.bbox_max = m.bbox_max.cwiseMax(mesh.vertices[v].cast<double>());
  }
  return outside;
}

// How much of the surface around the segment was scanned, direction by direction: the share
// of 12 sectors about the segment's mean vertex (in the plane's frame) holding two ring points.
double ringCoverage(const geometry::TriangleMesh& mesh, const segmentation::Segment& segment,
                    const std::vector<Eigen::Vector3d>& around, const PlaneFit& plane) {
  const Eigen::Vector3d u0 = plane.normal.unitOrthogonal(), w0 = plane.normal.cross(u0);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (std::uint32_t v : segment.vertices) centre += mesh.vertices[v].cast<double>();
  centre /= static_cast<double>(segment.vertices.size());
  constexpr int kSectors = 12;
  int hits[kSectors] = {0};
  for (const auto& p : around) {
    const Eigen::Vector3d d = p - centre;
    const double angle = std::atan2(d.dot(w0), d.dot(u0));  // -pi..pi
    const int sector = std::min(kSectors - 1, static_cast<int>((angle + M_PI) / (2.0 * M_PI) * kSectors));
    ++hits[sector];
  }
  int covered = 0;
  for (int k = 0; k < kSectors; ++k) covered += hits[k] >= 2 ? 1 : 0;
  return static_cast<double>(covered) / kSectors;
}

// The segment's heights against the reference, and from them both methods' answers: the
// chapter's point counts, and the weighted type and certainty from the volumes beyond the
// noise band on either side. The depth follows `method`'s side. Returns the heights, one
// per segment vertex.
std::vector<double> measureHeights(const geometry::TriangleMesh& mesh, const segmentation::Segment& segment,
                                   const ReferenceSurface& reference, const std::vector<double>& vertex_area,
                                   double band, CertaintyMethod method, SegmentMeasurement& m) {
  std::vector<double> h(segment.vertices.size());
  double volume_above = 0.0, volume_below = 0.0, max_above = 0.0, max_below = 0.0;
  for (std::size_t i = 0; i < segment.vertices.size(); ++i) {
    h[i] = reference.height(mesh.vertices[segment.vertices[i]].cast<double>());
    if (h[i] > 0.0) ++m.points_above;
    else if (h[i] < 0.0) ++m.points_below;
    max_above = std::max(max_above, h[i]);
    max_below = std::max(max_below, -h[i]);
    if (std::abs(h[i]) > band) (h[i] > 0 ? volume_above : volume_below) += vertex_area[i] * std::abs(h[i]);
  }
  const std::size_t counted = m.points_above + m.points_below;
  m.point_count_type = m.points_above > m.points_below ? report::DeformationType::Ding : report::DeformationType::Dent;
  m.point_count_certainty = counted ? static_cast<double>(std::max(m.points_above, m.points_below)) / counted : 0.5;

  const double volume = volume_above + volume_below;
  const double dominance = volume > 0.0 ? (volume_above - volume_below) / volume : 0.0;
  m.weighted_type = volume > 0.0 ? (dominance > 0.0 ? report::DeformationType::Ding : report::DeformationType::Dent)
                                 : m.point_count_type;
  const report::DeformationType decided = method == CertaintyMethod::PointCount ? m.point_count_type : m.weighted_type;
  m.depth_mm = decided == report::DeformationType::Ding ? max_above : max_below;
  const double z = m.depth_mm / m.noise_mm;
  m.weighted_certainty = 0.5 + 0.5 * std::abs(dominance) * (1.0 - std::exp(-0.5 * z * z));
  return h;
}

// The slot of the point deepest on the deciding side (side: +1 ding, -1 dent).
std::size_t deepestOnSide(const std::vector<double>& h, double side) {
  std::size_t deepest = 0;
  for (std::size_t i = 0; i < h.size(); ++i)
    if (h[i] * side > h[deepest] * side) deepest = i;
  return deepest;
}

// The footprint: the points that deviate on the deciding side by more than the noise band
// and more than half the depth, connected through the segment's triangles to the deepest
// point (isolated noise spikes elsewhere in the segment do not widen it). Half depth makes
// the size independent of the noise: its extent is the full width at half depth, half the
// diameter of a cosine bell. Slots into the segment's vertices.
std::vector<std::size_t> footprintOf(const geometry::TriangleMesh& mesh, const segmentation::Segment& segment,
                                     const std::vector<double>& h, double side, double band, double depth) {
  std::vector<std::size_t> footprint;
  const std::size_t deepest = deepestOnSide(h, side);
  std::vector<std::uint32_t> parent(h.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<std::uint32_t>(i);
  auto find = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const double level = std::max(band, 0.5 * depth);
  auto deviates = [&](std::size_t i) { return h[i] * side > level && h[i] * side > band; };
  for (std::uint32_t t : segment.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = slotIn(segment, mesh.triangles[t][k]), b = slotIn(segment, mesh.triangles[t][(k + 1) % 3]);
      if (deviates(a) && deviates(b)) parent[find(static_cast<std::uint32_t>(a))] = find(static_cast<std::uint32_t>(b));
    }
  if (deviates(deepest)) {
    const std::uint32_t root = find(static_cast<std::uint32_t>(deepest));
    for (std::size_t i = 0; i < h.size(); ++i)
      if (deviates(i) && find(static_cast<std::uint32_t>(i)) == root) footprint.push_back(i);
  }
  return footprint;
}

// The footprint's depth^2-weighted centroid, its box, and its in-plane principal extents.
void describeFootprint(const geometry::TriangleMesh& mesh, const segmentation::Segment& segment,
                       const std::vector<double>& h, const std::vector<std::size_t>& footprint, SegmentMeasurement& m) {
  const Eigen::Vector3d n = m.plane.normal;
  const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
  std::vector<Eigen::Vector2d> flat(footprint.size());
  Eigen::Vector3d weighted_sum = Eigen::Vector3d::Zero();
  double weight_sum = 0.0;
  for (std::size_t k = 0; k < footprint.size(); ++k) {
    const Eigen::Vector3d p = mesh.vertices[segment.vertices[footprint[k]]].cast<double>();
    flat[k] = Eigen::Vector2d((p - m.plane.point).dot(u), (p - m.plane.point).dot(w));
    const double wgt = h[footprint[k]] * h[footprint[k]] + 1e-12;
    weighted_sum += wgt * p;
    weight_sum += wgt;
  }
  m.centroid = weighted_sum / weight_sum;
  // The box of the deformation, not of its segment (which may hold more feature voxels):
  // the half-depth footprint's box, doubled about the centroid like the width.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (std::size_t k : footprint) {
    const Eigen::Vector3d p = mesh.vertices[segment.vertices[k]].cast<double>();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  m.bbox_min = m.centroid + 2.0 * (lo - m.centroid);
  m.bbox_max = m.centroid + 2.0 * (hi - m.centroid);
  const double mean_edge = segment.triangles.empty() ? 0.0 : std::sqrt(2.0 * m.area_mm2 / segment.triangles.size());
  std::tie(m.width_mm, m.height_mm) = footprintDiameters(flat, mean_edge);
}
}  // namespace

SegmentMeasurement DeformationClassifier::measureWhole(const segmentation::Segment& segment) const {
  const geometry::TriangleMesh& mesh = *mesh_;
  SegmentMeasurement m;
  m.segment_id = segment.id;
  m.touches_mesh_border = segment.touches_mesh_border;

  std::vector<double> vertex_area;
  const Eigen::Vector3d outside = measureExtent(mesh, segment, vertex_area, m);
  if (segment.vertices.empty()) {
    m.bbox_min.setZero();
    m.bbox_max.setZero();
    m.problem = "no mesh inside the segment";
    return m;
  }
  m.centroid = 0.5 * (m.bbox_min + m.bbox_max);

  std::vector<Eigen::Vector3d> around;
  around.reserve(segment.boundary_vertices.size());
  for (std::uint32_t v : segment.boundary_vertices) around.push_back(mesh.vertices[v].cast<double>());
  if (around.size() < min_boundary_points_) {
    m.problem = "too few points around the segment to fit a reference plane";
    return m;
  }
  const ReferenceSurface reference = fitReferenceSurface(around, outside, reference_);
  m.plane = reference.plane;
  m.reference = reference.kind;
  if (!m.plane.valid) {
    m.problem = "the points around the segment do not span a plane";
    return m;
  }
  m.noise_mm = std::max(reference.robust_sigma, 1e-6);
  m.surround_coverage = ringCoverage(mesh, segment, around, m.plane);
  const double band = noise_band_ * m.noise_mm;
  const std::vector<double> h = measureHeights(mesh, segment, reference, vertex_area, band, method_, m);
  const report::DeformationType decided = method_ == CertaintyMethod::PointCount ? m.point_count_type : m.weighted_type;
  const double side = decided == report::DeformationType::Ding ? 1.0 : -1.0;
  const std::vector<std::size_t> footprint = footprintOf(mesh, segment, h, side, band, m.depth_mm);
  if (footprint.empty()) {
    // Nothing stands out of the noise: no footprint, so zero width (rejected as too small),
    // the deepest point as the centroid.
    m.centroid = mesh.vertices[segment.vertices[deepestOnSide(h, side)]].cast<double>();
    return m;
  }
  describeFootprint(mesh, segment, h, footprint, m);
  return m;
}

}  // namespace dingdent::classification
