#include "dingdent/viz/run_folder.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>
#include <pcl/io/ply_io.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"

namespace dingdent::viz {
namespace fs = std::filesystem;
namespace {

Eigen::Vector3d vec3(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 3) return Eigen::Vector3d::Zero();
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

double number(const nlohmann::json& j, const char* key, double fallback = 0.0) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

report::Deformation parseDeformation(const nlohmann::json& j) {
  report::Deformation d;
  d.id = j.value("id", 0);
  d.type = j.value("type", std::string("dent")) == "ding" ? report::DeformationType::Ding : report::DeformationType::Dent;
  d.certainty = number(j, "certainty", 0.5);
  d.centroid = vec3(j.value("centroid", nlohmann::json()));
  d.normal = vec3(j.value("normal", nlohmann::json()));
  if (d.normal.norm() < 1e-9) d.normal = Eigen::Vector3d::UnitZ();
  d.normal.normalize();
  d.area_mm2 = number(j, "area_mm2");
  d.depth_mm = number(j, "depth_mm");
  d.width_mm = number(j, "width_mm");
  d.height_mm = number(j, "height_mm");
  if (j.contains("bbox")) {
    d.bbox_min = vec3(j["bbox"].value("min", nlohmann::json()));
    d.bbox_max = vec3(j["bbox"].value("max", nlohmann::json()));
  } else {
    d.bbox_min = d.bbox_max = d.centroid;
  }
  d.reason = j.value("reason", std::string());
  return d;
}

std::optional<AnalysisSummary> parseAnalysis(const nlohmann::json& stages) {
  if (!stages.is_array()) return std::nullopt;
  for (const auto& s : stages) {
    if (s.value("name", std::string()) != "analysis.octree" || !s.contains("histogram")) continue;
    AnalysisSummary a;
    a.level = s.value("level", 0);
    a.cell_size_mm = number(s, "cell_size_mm");
    a.root_origin = vec3(s.value("root_origin_mm", nlohmann::json()));
    a.root_size_mm = number(s, "root_size_mm");
    a.metric = s.value("metric", std::string("s"));
    a.nodes = s.value("nodes", std::size_t{0});
    a.feature_nodes = s.value("feature_nodes", std::size_t{0});
    if (s.contains("threshold")) {
      const auto& t = s["threshold"];
      a.threshold = number(t, "value");
      a.threshold_bin = t.value("bin", 257);
      a.threshold_method = t.value("method", std::string());
    }
    const auto& h = s["histogram"];
    a.histogram_min = number(h, "min");
    a.histogram_max = number(h, "max");
    if (h.contains("counts") && h["counts"].is_array())
      for (const auto& c : h["counts"]) a.histogram_counts.push_back(c.is_number() ? c.get<double>() : 0.0);
    return a;
  }
  return std::nullopt;
}

// Reads x y z [nx ny nz] [s] [deviation] [segment] and the faces of a PLY mesh; false when it has no faces.
// segment is an int property (a float one in runs written before writers.ply wrote ints).
bool readMeshFile(const fs::path& path, RunFolder& run) {
  pcl::PolygonMesh blob;
  if (pcl::io::loadPLYFile(path.string(), blob) < 0 || blob.polygons.empty()) return false;
  const auto& cloud = blob.cloud;
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  auto field = [&](const char* name) -> const pcl::PCLPointField* {
    for (const auto& f : cloud.fields)
      if (f.name == name && f.datatype == pcl::PCLPointField::FLOAT32 && f.count == 1) return &f;
    return nullptr;
  };
  auto intField = [&](const char* name) -> const pcl::PCLPointField* {
    for (const auto& f : cloud.fields)
      if (f.name == name && f.datatype == pcl::PCLPointField::INT32 && f.count == 1) return &f;
    return nullptr;
  };
  auto value = [&](const pcl::PCLPointField* f, std::size_t i) {
    float v;
    std::memcpy(&v, &cloud.data[i * cloud.point_step + f->offset], sizeof v);
    return v;
  };
  const auto *fx = field("x"), *fy = field("y"), *fz = field("z");
  if (!fx || !fy || !fz || cloud.data.size() < n * cloud.point_step) return false;
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices.resize(n);
  for (std::size_t i = 0; i < n; ++i) mesh->vertices[i] = {value(fx, i), value(fy, i), value(fz, i)};
  if (const auto *nx = field("nx"), *ny = field("ny"), *nz = field("nz"); nx && ny && nz) {
    mesh->vertex_normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) mesh->vertex_normals[i] = {value(nx, i), value(ny, i), value(nz, i)};
  }
  for (const auto& p : blob.polygons) {
    if (p.vertices.size() < 3) continue;
    bool ok = true;
    for (auto v : p.vertices) ok = ok && static_cast<std::size_t>(v) < n;
    if (!ok) continue;
    for (std::size_t k = 1; k + 1 < p.vertices.size(); ++k)
      mesh->triangles.emplace_back(static_cast<int>(p.vertices[0]), static_cast<int>(p.vertices[k]),
                                   static_cast<int>(p.vertices[k + 1]));
  }
  if (mesh->triangles.empty()) return false;
  if (const auto* fs_ = field("s")) {
    run.vertex_s.resize(n);
    for (std::size_t i = 0; i < n; ++i) run.vertex_s[i] = value(fs_, i);
  }
  if (const auto* fd = field("deviation")) {
    run.vertex_deviation.resize(n);
    for (std::size_t i = 0; i < n; ++i) run.vertex_deviation[i] = value(fd, i);
  }
  if (const auto* fg = field("segment")) {
    run.vertex_segment.resize(n);
    for (std::size_t i = 0; i < n; ++i) run.vertex_segment[i] = value(fg, i);
  } else if (const auto* fi = intField("segment")) {
    run.vertex_segment.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::int32_t v;
      std::memcpy(&v, &cloud.data[i * cloud.point_step + fi->offset], sizeof v);
      run.vertex_segment[i] = static_cast<float>(v);
    }
  }
  run.mesh = mesh;
  run.mesh_file = path;
  return true;
}

// The report's bbox of a segment is the box of its vertices: match each deformation to the
// mesh segment whose vertex box is closest to it.
void matchSegments(RunFolder& run) {
  if (!run.mesh || run.vertex_segment.empty()) return;
  std::map<int, std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  for (std::size_t i = 0; i < run.vertex_segment.size(); ++i) {
    const int s = static_cast<int>(std::lround(run.vertex_segment[i]));
    if (s <= 0) continue;
    const Eigen::Vector3d p = run.mesh->vertices[i].cast<double>();
    auto it = boxes.find(s);
    if (it == boxes.end()) {
      boxes.emplace(s, std::make_pair(p, p));
    } else {
      it->second.first = it->second.first.cwiseMin(p);
      it->second.second = it->second.second.cwiseMax(p);
    }
  }
  for (auto& item : run.deformations) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [s, box] : boxes) {
      const double e = (box.first - item.d.bbox_min).norm() + (box.second - item.d.bbox_max).norm();
      if (e < best) best = e, item.segment = s;
    }
    const double size = (item.d.bbox_max - item.d.bbox_min).norm();
    if (best > 0.25 * size + 1e-3) item.segment = 0;  // nothing close: do not guess
  }
}

}  // namespace

std::size_t RunFolder::keptCount() const {
  std::size_t n = 0;
  for (const auto& d : deformations) n += d.kept ? 1 : 0;
  return n;
}

int RunFolder::findKept(int id) const {
  for (std::size_t i = 0; i < deformations.size(); ++i)
    if (deformations[i].kept && deformations[i].d.id == id) return static_cast<int>(i);
  return -1;
}

fs::path RunFolder::inputScan() const {
  const std::string input = report.value("input", std::string());
  if (input.empty()) return {};
  std::error_code ec;
  const fs::path p(input);
  if (fs::is_regular_file(p, ec)) return p;
  if (p.is_relative()) {
    const fs::path beside = dir.parent_path() / p;
    if (fs::is_regular_file(beside, ec)) return beside;
  }
  return {};
}

std::string RunFolder::inputName() const {
  const std::string input = report.value("input", std::string());
  return input.empty() ? dir.filename().string() : fs::path(input).filename().string();
}

RunFolder loadRunFolder(const fs::path& dir) {
  RunFolder run;
  run.dir = dir;
  const fs::path json_path = dir / "report.json";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), "is not a run folder (no such folder)");
  if (!fs::is_regular_file(json_path, ec))
    throw InputError(dir.string(), "is not a run folder: it has no report.json (make one with `dingdent run SCAN --output DIR`)");
  try {
    std::ifstream in(json_path);
    run.report = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(json_path.string(), std::string("is not valid JSON: ") + e.what());
  }
  if (!run.report.is_object() || !run.report.contains("deformations") || !run.report["deformations"].is_array())
    throw InputError(json_path.string(), "is not a dingdent report (no \"deformations\" list)");
  for (const auto& j : run.report["deformations"]) run.deformations.push_back({parseDeformation(j), true, 0});
  if (run.report.contains("rejected") && run.report["rejected"].is_array())
    for (const auto& j : run.report["rejected"]) run.deformations.push_back({parseDeformation(j), false, 0});
  run.analysis = parseAnalysis(run.report.value("stages", nlohmann::json()));

  // The mesh: mesh.ply first, then any other .ply the run wrote that has faces.
  std::vector<std::string> candidates{"mesh.ply"};
  if (run.report.contains("files") && run.report["files"].is_array())
    for (const auto& f : run.report["files"])
      if (f.is_string() && fs::path(f.get<std::string>()).extension() == ".ply") candidates.push_back(f.get<std::string>());
  for (const auto& name : candidates) {
    const fs::path p = dir / name;
    if (!fs::is_regular_file(p, ec)) continue;
    try {
      if (readMeshFile(p, run)) break;
    } catch (const std::exception& e) {
      log::warn(p.string() + ": cannot read it as a mesh (" + e.what() + ")");
    }
  }
  matchSegments(run);
  return run;
}

}  // namespace dingdent::viz
