// dingdent reconstruct INPUT OUTPUT.ply [--radii R1,R2,... | --radius-factors F1,F2,...]:
// meshes a cloud with ball pivoting (modules/surface), estimating oriented normals first when
// the input has none, and writes the mesh.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "option_values.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/common/temporary_output.h"
#include "dingdent/filters/normal_estimation.h"
#include "dingdent/filters/point_spacing.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/io/scan_writer.h"
#include "dingdent/surface/ball_pivoting.h"

namespace dingdent::app {
namespace {

struct ReconstructArgs {
  std::string input, output, viewpoint, units = "mm";
  std::vector<double> radii, factors;
  double normal_radius_factor = 3.0;
};


// Written beside under a temporary name, renamed once complete: a stopped or failed
// reconstruct leaves no half-written mesh (temporary_output.h).
void writeMeshAtomically(const std::string& path, const geometry::TriangleMesh& mesh) {
  namespace fs = std::filesystem;
  sweepStaleTemporaries(fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path("."));
  TemporaryOutput output(temporaryPathFor(path, true));
  try {
    io::writeMesh(output.path().string(), mesh);
  } catch (const InputError& e) {
    throw InputError(path, e.problem());  // the file the user named, not the temporary
  }
  output.commit([&] {
    std::error_code ec;
    fs::rename(output.path(), path, ec);
    if (ec) throw InputError(path, "cannot write (" + ec.message() + ")");
  });
}

int runReconstruct(const ReconstructArgs& args) {
  for (double r : args.radii)
    if (!(r > 0.0)) throw InputError("--radii", "every radius must be a positive number of mm");
  for (double f : args.factors)
    if (!(f > 0.0)) throw InputError("--radius-factors", "every factor must be positive");
  io::ScanReadOptions read_options;
  read_options.unit_scale = args.units == "m" ? 1000.0 : 1.0;
  const io::Scan scan = io::readScan(args.input, read_options);
  if (scan.mesh) log::info(args.input + " already has faces: meshing its vertices again, the faces are ignored");
  CloudPtr cloud = scan.cloud;
  if (!scan.has_normals) {
    Eigen::Vector3f viewpoint;
    if (!args.viewpoint.empty()) {
      viewpoint = parseXyzOption(args.viewpoint, "--viewpoint");
    } else if (scan.viewpoint) {
      viewpoint = *scan.viewpoint;
    } else {
      viewpoint = filters::heuristicViewpoint(*cloud);
      std::ostringstream os;
      os << "no viewpoint given: normals face (" << viewpoint.x() << ", " << viewpoint.y() << ", " << viewpoint.z()
         << ") mm, on the +z side of the cloud's least principal axis (use --viewpoint X,Y,Z)";
      log::warn(os.str());
    }
    filters::NormalEstimationSettings settings;
    settings.radius = args.normal_radius_factor * filters::meanPointSpacing(*cloud, filters::kSurfaceSpacing);
    if (!(settings.radius > 0.0)) throw InputError(args.input, "fewer than two distinct points: nothing to mesh");
    std::size_t dropped = 0;
    cloud = filters::estimateNormals(*cloud, settings, viewpoint, &dropped);
    if (dropped) log::detail(std::to_string(dropped) + " points had too few neighbours for a normal and were dropped");
  } else if (!args.viewpoint.empty()) {
    cloud = filters::orientNormalsToward(*cloud, parseXyzOption(args.viewpoint, "--viewpoint"));
  }
  if (!cloud || cloud->empty()) throw InputError(args.input, "no points left to mesh");

  surface::BallPivoting bpa;
  bpa.setInputCloud(cloud);
  if (!args.radii.empty()) bpa.setRadii(args.radii);
  else if (!args.factors.empty()) bpa.setRadiusFactors(args.factors);
  geometry::TriangleMesh mesh;
  bpa.reconstruct(mesh);
  const auto& st = bpa.stats();
  std::ostringstream radii;
  for (std::size_t i = 0; i < st.radii.size(); ++i) radii << (i ? "," : "") << st.radii[i];
  if (mesh.triangles.empty())
    throw InputError(args.input, "no triangle could be made with radii " + radii.str() +
                                     " mm: are they smaller than the point spacing? (try --radius-factors 2,4)");
  writeMeshAtomically(args.output, mesh);
  const auto topo = geometry::analyzeTopology(mesh);
  std::printf("%zu points -> %zu triangles (radii %s mm, %zu boundary edges, %zu points unused) -> %s\n", cloud->size(),
              topo.triangles, radii.str().c_str(), topo.boundary_edges, st.unused_points, args.output.c_str());
  return 0;
}

}  // namespace

void addReconstructCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ReconstructArgs>();
  CLI::App* cmd = app.add_subcommand("reconstruct", "mesh a cloud with ball pivoting and write the mesh (PLY)");
  cmd->add_option("input", args->input, "cloud: .pcd .ply .obj .stl .xyz .txt (mm unless --units m)")->required();
  cmd->add_option("output", args->output, "mesh to write: .ply (or .obj, .stl)")->required();
  auto* radii = cmd->add_option("--radii", args->radii, "ball radii in mm, e.g. 1.5,3")->delimiter(',');
  auto* factors = cmd->add_option("--radius-factors", args->factors,
                                  "radii as multiples of the mean point spacing (default 1.5,3)")->delimiter(',');
  radii->excludes(factors);
  cmd->add_option("--viewpoint", args->viewpoint, "where the scanner stood, X,Y,Z in mm: normals face it");
  cmd->add_option("--units", args->units, "units of the input coordinates")
      ->check(CLI::IsMember({"mm", "m"}))->capture_default_str();
  cmd->add_option("--normal-radius-factor", args->normal_radius_factor,
                  "when the input has no normals: estimation radius as a multiple of the mean spacing")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return runReconstruct(*args); }; });
}

}  // namespace dingdent::app
