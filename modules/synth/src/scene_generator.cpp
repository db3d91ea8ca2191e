#include "dingdent/synth/scene_generator.h"

#include "corpus_sampler.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <pcl/io/pcd_io.h>

#include <filesystem>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "dingdent/common/error.h"
#include "dingdent/common/temporary_output.h"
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
    t.conditions = d.conditions;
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

namespace {

pcl::PointNormal cloudPoint(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  pcl::PointNormal q;
  q.x = static_cast<float>(p.x());
  q.y = static_cast<float>(p.y());
  q.z = static_cast<float>(p.z());
  q.normal_x = static_cast<float>(n.x());
  q.normal_y = static_cast<float>(n.y());
  q.normal_z = static_cast<float>(n.z());
  q.curvature = 0.0f;
  return q;
}

// Fisher-Yates with the synthesizer's own generator (std::shuffle differs between libraries).
void shufflePoints(Cloud& cloud, std::uint64_t seed) {
  Random rng = Random(seed).fork(11);
  for (std::size_t i = cloud.size(); i > 1; --i) std::swap(cloud.points[i - 1], cloud.points[rng.index(i)]);
}

// The second pass: the same scanner from an offset viewpoint, its points then moved by the
// registration error (a small rotation about a random axis through the panel origin and a
// translation in a random direction).
void addSecondPass(const SceneSpec& s, const PanelSurface& surface, GeneratedScene& scene) {
  ScannerParams params = s.scanner;
  params.viewpoint += s.passes.viewpoint_offset_mm;
  if (!params.look_at) params.look_at = Eigen::Vector3d::Zero();
  ScannerModel scanner;
  scanner.setParams(params);
  const RangeGrid second = scanner.scan(surface, s.seed ^ 0x9e3779b97f4a7c15ULL);
  Random rng = Random(s.seed).fork(12);
  auto randomDirection = [&rng] {
    Eigen::Vector3d v(rng.normal(), rng.normal(), rng.normal());
    return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitX();
  };
  const Eigen::Matrix3d r(Eigen::AngleAxisd(s.passes.misregistration_deg * M_PI / 180.0, randomDirection()));
  const Eigen::Vector3d t = s.passes.misregistration_mm * randomDirection();
  for (std::size_t k = 0; k < second.size(); ++k) {
    if (!second.valid[k]) continue;
    scene.extra_points.push_back(r * second.points[k] + t);
    scene.extra_normals.push_back(r * second.normals[k]);
  }
}

// A point of the background seen along the ray from the viewpoint, with noise along the ray;
// nothing when the panel hides it.
void addBackgroundPoint(const Eigen::Vector3d& ideal, const Eigen::Vector3d& normal, const Eigen::Vector3d& viewpoint,
                        const PanelSurface& surface, double sigma, Random& rng, GeneratedScene& scene) {
  const Eigen::Vector3d ray = ideal - viewpoint;
  const double range = ray.norm();
  const Eigen::Vector3d dir = ray / range;
  const auto hit = surface.intersect(viewpoint, dir);
  if (hit && hit->range < range - 1.0) return;
  scene.extra_points.push_back(ideal + rng.normal(0.0, sigma) * dir);
  scene.extra_normals.push_back(normal);
  ++scene.background_points;
}

constexpr double kBackgroundBudget = 250000.0;

void addBackground(const SceneSpec& s, const PanelSurface& surface, GeneratedScene& scene) {
  const BackgroundSpec& b = s.background;
  const Eigen::Vector3d viewpoint = s.sampling == Sampling::Scanner ? s.scanner.viewpoint : s.exact_viewpoint;
  const double spacing = s.sampling == Sampling::Scanner ? s.scanner.spacing_mm : s.exact_spacing_mm;
  const double sigma = s.sampling == Sampling::Scanner ? s.scanner.noise_sigma_mm : 0.0;
  const Eigen::Vector2d half = 0.5 * s.outline.size_mm;
  Random rng = Random(s.seed).fork(13);
  if (b.wall_distance_mm > 0.0) {
    // The wall is seen from farther away: its spacing grows with the range.
    const double z = surface.minHeight() - b.wall_distance_mm;
    const double range_ratio = (viewpoint.z() - z) / std::max(1.0, viewpoint.z());
    const Eigen::Vector2d extent = half * (1.0 + 2.0 * b.wall_margin);
    // At most about kBackgroundBudget wall points: a fine scan's wall is thinned, not dropped.
    const double step = std::max(spacing * std::max(1.0, range_ratio),
                                 std::sqrt(4.0 * extent.x() * extent.y() / kBackgroundBudget));
    for (double y = -extent.y(); y <= extent.y(); y += step)
      for (double x = -extent.x(); x <= extent.x(); x += step)
        addBackgroundPoint({x, y, z}, Eigen::Vector3d::UnitZ(), viewpoint, surface, sigma, rng, scene);
  }
  if (b.neighbour) {
    // The next panel across the gap continues the panel's shape (without its features or hem).
    const bool along_x = b.neighbour_side[1] == 'x';
    const double sign = b.neighbour_side[0] == '+' ? 1.0 : -1.0;
    const double start = (along_x ? half.x() : half.y()) + b.neighbour_gap_mm;
    const double across = along_x ? half.y() : half.x();
    const double step = std::max(spacing, std::sqrt(2.0 * across * b.neighbour_width_mm / kBackgroundBudget));
    for (double u = start; u <= start + b.neighbour_width_mm; u += step)
      for (double v = -across; v <= across; v += step) {
        const Eigen::Vector2d xy = along_x ? Eigen::Vector2d(sign * u, v) : Eigen::Vector2d(v, sign * u);
        const Eigen::Vector3d p(xy.x(), xy.y(), surface.shapeHeight(xy) + b.neighbour_step_mm);
        addBackgroundPoint(p, Eigen::Vector3d::UnitZ(), viewpoint, surface, sigma, rng, scene);
      }
  }
}

// Defects pushed into a real scan: its own noise, ripple, gaps and background stay as they are.
GeneratedScene generateRealScan(const SceneSpec& s) {
  RealScanInjection options;
  options.file = s.real_scan->file;
  options.count = s.real_scan->count;
  options.organised = s.real_scan->organised;
  GeneratedScene scene;
  scene.name = s.name;
  auto real = std::make_shared<InjectedScan>(injectIntoRealScan(options, s.seed));
  auto cloud = std::make_shared<Cloud>();
  for (const Eigen::Vector3f& p : real->points)
    if (p.allFinite()) cloud->push_back(cloudPoint(p.cast<double>(), Eigen::Vector3d::Zero()));
  scene.cloud = cloud;
  scene.viewpoint = real->viewpoint;
  scene.truth = real->truth;
  scene.truth.split = s.split;
  scene.truth.units = s.real_scan->units;
  scene.truth.conditions = s.conditions;
  scene.truth.drawn_json = s.drawn_json;
  for (std::size_t i = 0; i < scene.truth.deformations.size(); ++i) {
    // Every defect of a real scan is labelled the same way as the synthesized ones.
    auto& c = scene.truth.deformations[i].conditions;
    c["profile"] = scene.truth.deformations[i].profile;
    c["placement"] = "real scan";
    c["size"] = "in range";
    c["feature_distance"] = "real scan";
    const double ratio = scene.truth.deformations[i].depth_mm / std::max(1e-9, real->ripple_rms_mm);
    c["depth_to_noise"] = depthToNoiseLabel(ratio);
  }
  scene.real = real;
  return scene;
}

}  // namespace

GeneratedScene SceneGenerator::generate() const {
  const SceneSpec& s = spec_;
  GeneratedScene scene;
  scene.name = s.name;
  if (s.real_scan) return generateRealScan(s);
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
    if (s.sampling == Sampling::Scanner && s.passes.count > 1) addSecondPass(s, *surface, scene);
    if (s.background.any()) addBackground(s, *surface, scene);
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
  scene.truth.split = s.split;
  scene.truth.units = s.output.units;
  scene.truth.conditions = s.conditions;
  scene.truth.drawn_json = s.drawn_json;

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
      cloud->push_back(cloudPoint(pose * scene.grid.points[k], rot * scene.grid.normals[k]));
    }
    for (std::size_t k = 0; k < scene.extra_points.size(); ++k)
      cloud->push_back(cloudPoint(pose * scene.extra_points[k], rot * scene.extra_normals[k]));
    if (s.output.shuffle) shufflePoints(*cloud, s.seed);
    scene.cloud = cloud;
  }
  scene.cloud->sensor_origin_ = Eigen::Vector4f(static_cast<float>(scene.viewpoint.x()),
                                                static_cast<float>(scene.viewpoint.y()),
                                                static_cast<float>(scene.viewpoint.z()), 0.0f);
  return scene;
}

namespace {

// The scanner's grid as an organised PCD: one point per ray, NaN where it found nothing,
// binary_compressed as sensors' SDKs write it, the viewpoint in the header.
void writeOrganisedPcd(const std::string& path, const GeneratedScene& scene, const Eigen::Isometry3d& pose, double scale) {
  pcl::PointCloud<pcl::PointXYZ> grid;
  grid.width = static_cast<std::uint32_t>(scene.grid.width);
  grid.height = static_cast<std::uint32_t>(scene.grid.height);
  grid.is_dense = false;
  grid.points.resize(scene.grid.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t k = 0; k < scene.grid.size(); ++k) {
    pcl::PointXYZ& q = grid.points[k];
    if (!scene.grid.valid[k]) {
      q.x = q.y = q.z = nan;
      continue;
    }
    const Eigen::Vector3d p = scale * (pose * scene.grid.points[k]);
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
  }
  const Eigen::Vector3d v = scale * scene.viewpoint;
  grid.sensor_origin_ = Eigen::Vector4f(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()), 0.0f);
  if (pcl::io::savePCDFileBinaryCompressed(path, grid) != 0) throw InputError(path, "cannot write the organised PCD");
}

void renameInto(const std::string& from, const std::string& to) {
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (ec) throw InputError(to, "cannot move the finished file into place (" + ec.message() + ")");
}

}  // namespace

std::vector<std::string> SceneGenerator::write(const GeneratedScene& scene, const std::string& dir) const {
  const SceneSpec& s = spec_;
  const std::string& f = s.output.format;
  const bool mesh_format = f == "ply" || f == "obj" || f == "stl";
  const bool cloud_format = f == "ply" || f == "pcd" || f == "xyz";
  const double scale = s.output.units == "m" ? 1e-3 : 1.0;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, "cannot create the output folder (" + ec.message() + ")");
  const std::string scan_name = scene.name + "." + (scene.real ? std::string("pcd") : f);
  const std::string scan_path = (std::filesystem::path(dir) / scan_name).string();
  // Temporary names beside the final ones (removed on a stop signal or an error), renamed
  // into place once complete: a stopped synth never leaves a half-written scan that a later
  // evaluation would read. They keep the extension the writers go by.
  TemporaryOutput scan_output(temporaryPathFor(scan_path, true));
  const std::string scan_tmp = scan_output.path().string();
  if (scene.real) {
    writeInjectedScan(*scene.real, scan_tmp, s.real_scan->units == "m");
  } else if (scene.mesh) {
    if (!mesh_format) throw InputError(s.name, "output format '" + f + "' cannot hold a mesh (use ply, obj or stl)");
    if (scale == 1.0) {
      io::writeMesh(scan_tmp, *scene.mesh);
    } else {
      geometry::TriangleMesh scaled = *scene.mesh;
      for (auto& v : scaled.vertices) v *= static_cast<float>(scale);
      io::writeMesh(scan_tmp, scaled);
    }
  } else if (s.output.organised) {
    writeOrganisedPcd(scan_tmp, scene, s.pose(), scale);
  } else {
    if (!cloud_format) throw InputError(s.name, "output format '" + f + "' holds meshes only; set output.mesh: true");
    if (scale == 1.0) {
      io::writeCloud(scan_tmp, *scene.cloud, s.output.normals);
    } else {
      Cloud scaled = *scene.cloud;
      for (auto& q : scaled.points) q.getVector3fMap() *= static_cast<float>(scale);
      scaled.sensor_origin_.head<3>() *= static_cast<float>(scale);
      io::writeCloud(scan_tmp, scaled, s.output.normals);
    }
  }
  evaluation::GroundTruth truth = scene.truth;
  truth.scan = scan_name;
  const std::string truth_name = scene.name + ".truth.json";
  const std::string truth_path = (std::filesystem::path(dir) / truth_name).string();
  TemporaryOutput truth_output(temporaryPathFor(truth_path, true));
  evaluation::writeGroundTruth(truth_output.path().string(), truth);
  // The scan first: a truth file is only ever beside a complete scan.
  scan_output.commit([&] { renameInto(scan_tmp, scan_path); });
  truth_output.commit([&] { renameInto(truth_output.path().string(), truth_path); });
  return {scan_name, truth_name};
}

}  // namespace dingdent::synth
