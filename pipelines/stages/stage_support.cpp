#include "stage_support.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/filters/panel_crown.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/pipeline/outside.h"

namespace dingdent::pipeline::stages {

const Cloud& requireCloud(const RunContext& context) {
  if (!context.data.cloud || context.data.cloud->empty()) throw InputError(context.input_path, "no points to work on");
  return *context.data.cloud;
}

const geometry::TriangleMesh& requireMesh(const RunContext& context, const char* stage, const char* purpose) {
  if (!context.data.mesh || context.data.mesh->triangles.empty())
    throw InputError(stage, std::string("there is no mesh ") + purpose);
  return *context.data.mesh;
}

void setCloud(RunContext& context, CloudPtr cloud, bool has_normals) {
  if (!cloud || cloud->empty()) throw InputError(context.input_path, "no points left");
  context.data.cloud = std::move(cloud);
  context.data.has_normals = has_normals;
}

Eigen::Vector3f resolveViewpoint(RunContext& context) {
  if (context.viewpoint.position) return *context.viewpoint.position;
  // Decided on this stage's cloud (outliers gone, even density), once: later stages reuse it.
  filters::PanelCrown crown;
  filters::RangeTails tails;
  const Eigen::Vector3f vp = viewpointFromShape(requireCloud(context), context.viewpoint, &crown, &context.range_tail_sample, &tails);
  // Read once (its memory given back): later stages reuse the viewpoint.
  std::vector<Eigen::Vector3f>().swap(context.range_tail_sample);
  context.stageReport()["crown"] = {{"sagitta_mm", crown.sagitta_mm}, {"noise_mm", crown.noise_mm},
                                    {"extent_mm", crown.extent_mm}, {"decided", crown.decided},
                                    {"border_roll", {{"drop_mm", crown.roll_drop_mm}, {"sectors", crown.roll_sectors},
                                                     {"sectors_agreeing", crown.roll_sectors_agreeing},
                                                     {"decided", crown.roll_decided}}},
                                    {"range_tails", {{"along", tails.along}, {"against", tails.against},
                                                     {"decided", tails.decided}}}};
  return vp;
}

void setSegments(RunContext& context, std::shared_ptr<const segmentation::SegmentSet> segments) {
  context.data.segments = std::move(segments);
  context.data.measurements.reset();
}

double minSizeSamples(const RunContext& context) {
  const auto& mesh = context.data.mesh;
  if (!mesh || mesh->vertices.empty()) return 0.0;
  // Per vertex the triangles use: points left out of the mesh sample nothing.
  std::vector<std::uint8_t> used(mesh->vertices.size(), 0);
  for (const auto& t : mesh->triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] >= 0 && static_cast<std::size_t>(t[k]) < used.size()) used[static_cast<std::size_t>(t[k])] = 1;
  const auto meshed = static_cast<double>(std::count(used.begin(), used.end(), std::uint8_t{1}));
  if (meshed == 0.0) return 0.0;
  const double vertex_area = geometry::totalArea(*mesh) / meshed;
  return vertex_area > 0.0 ? M_PI / 16.0 * context.min_size_mm * context.min_size_mm / vertex_area : 0.0;
}

double autoMinClusterSize(const RunContext& context, double mean_edge_mm) {
  const double disc_vertices = geometry::verticesInDisc(context.min_size_mm, mean_edge_mm);
  return std::max(5.0, std::round(0.1 * disc_vertices));
}

std::vector<ParamSpec> clusteringParams() {
  return {ParamSpec::realAuto("cluster_tolerance", "Euclidean clustering distance, mm; auto: 2 mean mesh edges", 0.001, 1e6),
          ParamSpec::realAuto("min_cluster_size",
                              "fewest flagged vertices in a segment; auto: a tenth of the vertices in a --min-size disc, at least 5",
                              1, 1e9),
          ParamSpec::integer("ring_steps", 3, "mesh-edge steps outside a segment that give its surrounding points", 1, 100)};
}

VertexClustering vertexClustering(const RunContext& context, const Parameters& p, const char* stage) {
  VertexClustering c;
  c.mean_edge_mm = geometry::meanEdgeLength(requireMesh(context, stage, "to analyse"));
  c.tolerance_mm = p.isAuto("cluster_tolerance") ? 2.0 * c.mean_edge_mm : p.getDouble("cluster_tolerance");
  c.min_points = p.isAuto("min_cluster_size") ? autoMinClusterSize(context, c.mean_edge_mm) : p.getDouble("min_cluster_size");
  c.ring_steps = static_cast<int>(p.getInt("ring_steps"));
  return c;
}

double autoResidualFitRadius(const RunContext& context, double mean_edge_mm) {
  return std::max(context.max_size_mm, 10.0 * mean_edge_mm);
}

std::string checkedOutputName(const std::string& name, const std::string& stage_type) {
  const std::filesystem::path p(name);
  if (name.empty() || p.is_absolute() || p.has_parent_path() || name == "." || name == "..")
    throw InputError(stage_type, "filename '" + name + "' must be a plain file name (it is written in the output folder)");
  return name;
}

}  // namespace dingdent::pipeline::stages
