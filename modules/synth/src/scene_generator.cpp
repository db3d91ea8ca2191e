#include "dingdent/synth/scene_generator.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <stdexcept>

#include "dingdent/common/error.h"
#include "dingdent/geometry/pcl_conversion.h"
#include "dingdent/io/scan_writer.h"
#include "dingdent/synth/exact_sampler.h"
#include "dingdent/synth/scanner_model.h"

namespace dingdent::synth {

Eigen::Isometry3d SceneSpec::pose() const {
  const Eigen::Vector3d r = rotate_deg * (M_PI / 180.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(translate_mm);
  t.rotate(Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()));
  return t;
}

evaluation::GroundTruth truthFromSurface(const PanelSurface& surface) {
  evaluation::GroundTruth truth;
  for (const Deformation& d : surface.deformations()) {
    evaluation::TruthDeformation t;
    t.type = deformationTypeName(d.type);
    t.center = surface.point(d.position);
    t.radius_mm = d.majorRadius();
    t.depth_mm = d.depth_mm;
    t.profile = deformationProfileName(d.profile);
    t.minor_radius_mm = d.minorRadius();
    t.orientation_deg = d.orientation_deg;
    t.normal = surface.undeformedNormal(d.position);
    truth.deformations.push_back(t);
  }
  return truth;
}

GeneratedScene SceneGenerator::generate() const {
  const SceneSpec& s = spec_;
  GeneratedScene scene;
  scene.name = s.name;
  try {
    auto surface = std::make_shared<PanelSurface>(s.shape, s.outline, s.features, s.deformations);
    scene.surface = surface;
    if (s.sampling == Sampling::Scanner) {
      ScannerModel scanner;
      scanner.setParams(s.scanner);
      scene.grid = scanner.scan(*surface, s.seed);
      scene.viewpoint = s.scanner.viewpoint;
    } else {
      ExactSampler sampler;
      sampler.setSpacing(s.exact_spacing_mm);
      scene.grid = sampler.sample(*surface);
      scene.viewpoint = s.exact_viewpoint;
    }
    scene.truth = truthFromSurface(*surface);
  } catch (const std::invalid_argument& e) {
    throw InputError(s.name, e.what());
  }
  if (scene.grid.validCount() == 0) throw InputError(s.name, "the scan has no points (is the panel in view?)");

  const Eigen::Isometry3d pose = s.pose();
  const Eigen::Matrix3d rot = pose.linear();
  scene.viewpoint = pose * scene.viewpoint;
  for (auto& t : scene.truth.deformations) {
    t.center = pose * t.center;
    t.normal = rot * t.normal;
  }
  scene.truth.viewpoint = scene.viewpoint;
  scene.truth.min_size_mm = s.min_size_mm;
  scene.truth.max_size_mm = s.max_size_mm;
  // The nominal sigma (before the incidence gain and the border band); exact samples have none.
  scene.truth.noise_sigma_mm = s.sampling == Sampling::Scanner ? s.scanner.noise_sigma_mm : 0.0;

  if (s.writesMesh()) {
    auto mesh = std::make_shared<geometry::TriangleMesh>(meshFromGrid(scene.grid));
    if (s.smoothing.iterations > 0) laplacianSmooth(*mesh, s.smoothing.iterations, s.smoothing.lambda, s.smoothing.mu);
    for (auto& v : mesh->vertices) v = (pose * v.cast<double>()).cast<float>();
    if (s.output.normals) geometry::computeVertexNormalsFromFaces(*mesh);
    scene.mesh = mesh;
    scene.cloud = geometry::cloudFromMeshVertices(*mesh);
  } else {
    auto cloud = std::make_shared<Cloud>();
    cloud->reserve(scene.grid.validCount());
    for (std::size_t k = 0; k < scene.grid.size(); ++k) {
      if (!scene.grid.valid[k]) continue;
      const Eigen::Vector3d p = pose * scene.grid.points[k];
      const Eigen::Vector3d n = rot * scene.grid.normals[k];
      pcl::PointNormal q;
      q.x = static_cast<float>(p.x());
      q.y = static_cast<float>(p.y());
      q.z = static_cast<float>(p.z());
      q.normal_x = static_cast<float>(n.x());
      q.normal_y = static_cast<float>(n.y());
      q.normal_z = static_cast<float>(n.z());
      q.curvature = 0.0f;
      cloud->push_back(q);
    }
    scene.cloud = cloud;
  }
  scene.cloud->sensor_origin_ = Eigen::Vector4f(static_cast<float>(scene.viewpoint.x()),
                                                static_cast<float>(scene.viewpoint.y()),
                                                static_cast<float>(scene.viewpoint.z()), 0.0f);
  return scene;
}

std::vector<std::string> SceneGenerator::write(const GeneratedScene& scene, const std::string& dir) const {
  const SceneSpec& s = spec_;
  const std::string& f = s.output.format;
  const bool mesh_format = f == "ply" || f == "obj" || f == "stl";
  const bool cloud_format = f == "ply" || f == "pcd" || f == "xyz";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, "cannot create the output folder (" + ec.message() + ")");
  const std::string scan_name = scene.name + "." + f;
  const std::string scan_path = (std::filesystem::path(dir) / scan_name).string();
  if (scene.mesh) {
    if (!mesh_format) throw InputError(s.name, "output format '" + f + "' cannot hold a mesh (use ply, obj or stl)");
    io::writeMesh(scan_path, *scene.mesh);
  } else {
    if (!cloud_format) throw InputError(s.name, "output format '" + f + "' holds meshes only; set output.mesh: true");
    io::writeCloud(scan_path, *scene.cloud, s.output.normals);
  }
  evaluation::GroundTruth truth = scene.truth;
  truth.scan = scan_name;
  const std::string truth_name = scene.name + ".truth.json";
  evaluation::writeGroundTruth((std::filesystem::path(dir) / truth_name).string(), truth);
  return {scan_name, truth_name};
}

}  // namespace dingdent::synth
