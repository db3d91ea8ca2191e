#include "dingdent/pipeline/scan_run.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <cmath>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/format.h"
#include "dingdent/common/log.h"
#include "dingdent/common/temporary_output.h"
#include "dingdent/filters/normal_estimation.h"
#include "dingdent/filters/scan_noise.h"
#include "dingdent/filters/range_tails.h"
#include "dingdent/filters/sensor_frame.h"
#include "dingdent/geometry/mesh_pieces.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/geometry/pcl_conversion.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/io/stated_units.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/chain_runner.h"
#include "dingdent/pipeline/memory_estimate.h"
#include "dingdent/pipeline/outside.h"
#include "dingdent/pipeline/run_context.h"
#include "dingdent/pipeline/unit_plausibility.h"
#include "dingdent/report/report_json.h"

namespace dingdent::pipeline {
namespace fs = std::filesystem;

namespace {

// Makes the mesh's outside face the viewpoint: triangles are flipped all together when
// most of the area faces away (a consistently wound mesh stays consistent).
bool orientMeshToward(geometry::TriangleMesh& mesh, const Eigen::Vector3f& viewpoint) {
  double facing = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    facing += mesh.faceNormalScaled(t).dot(viewpoint - mesh.centroid(t)) >= 0.0f ? mesh.triangleArea(t) : -mesh.triangleArea(t);
  if (facing >= 0.0) return false;
  for (auto& f : mesh.triangles) std::swap(f[1], f[2]);
  return true;
}

// A given mesh is meshed again from its vertices where its triangles leave an area of the
// smallest deformation asked for in pieces (geometry/mesh_pieces.h): a --min-size cube holding
// at least a fifth of a --min-size disc's vertices, and at least 10, that no triangle uses or
// that lie in pieces smaller than such a disc. Of the 60 mesh scenes of the corpus's train
// split and two draws of its distributions, the six with a sparse patch read 0.23-1.08 of a
// disc (and one without a sparse patch 0.42), the intact ones at most 0.17 where a disc
// holds more than 10 vertices (docs/design.md, "A mesh input in pieces").
bool inPiecesAtTheSmallestSize(const geometry::TriangleMesh& mesh, double min_size_mm) {
  const double edge = geometry::meanEdgeLength(mesh);
  const double disc_vertices = geometry::verticesInDisc(min_size_mm, edge);
  const auto pieces = geometry::findMeshPieces(mesh, static_cast<std::size_t>(std::ceil(disc_vertices)), min_size_mm);
  const double loose = static_cast<double>(pieces.densest_cell_loose);
  if (loose < std::max(10.0, 0.2 * disc_vertices)) return false;
  log::info("the mesh's triangles leave " + std::to_string(pieces.loose_vertices) + " of its " +
            std::to_string(mesh.vertices.size()) + " vertices in pieces smaller than a --min-size disc (" +
            std::to_string(pieces.densest_cell_loose) + " within one --min-size cube, a disc holds " +
            std::to_string(static_cast<long>(std::lround(disc_vertices))) + "): meshed again from its vertices");
  return true;
}

// Puts the scan into the context, deciding which side is the panel's outside.
void prepareInput(io::Scan& scan, const ScanRunOptions& options, RunContext& context) {
  context.data.cloud = scan.cloud;
  context.data.has_normals = scan.has_normals;
  if (options.viewpoint) {
    context.viewpoint = {options.viewpoint, "--viewpoint"};
  } else if (scan.viewpoint && (!scan.viewpoint_default || scan.organized)) {
    context.viewpoint = {scan.viewpoint, "PCD VIEWPOINT"};
  } else if (scan.viewpoint) {
    // PCL writes 0 0 0 1 0 0 0 when it knows no sensor; on a loose cloud it says nothing.
    log::detail("the PCD's VIEWPOINT is PCL's default (0 0 0, identity) on an unorganised cloud: not taken as the scanner");
  }
  if (!context.viewpoint.position && !scan.mesh && !scan.has_normals) {
    // A loose cloud straight from a camera: its points' rays leave the origin on a pixel grid.
    // Otherwise its points as read are kept for the stray ranges (pipeline/outside.h).
    if (filters::raysFromOriginOnPixelGrid(*scan.cloud)) context.viewpoint = {Eigen::Vector3f::Zero(), kSensorFrameSource};
    else context.range_tail_sample = filters::rangeTailSample(*scan.cloud);
  }
  if (scan.mesh) {
    auto mesh = scan.mesh;
    if (context.viewpoint.position) {
      if (orientMeshToward(*mesh, *context.viewpoint.position))
        log::info("mesh winding flipped so its outside faces the viewpoint (" + context.viewpoint.source + ")");
      geometry::computeVertexNormalsFromFaces(*mesh);
    } else {
      if (!mesh->hasVertexNormals()) geometry::computeVertexNormalsFromFaces(*mesh);
      context.viewpoint.source = "mesh winding";
      checkWindingAgainstCrown(*mesh);
    }
    context.data.cloud = geometry::cloudFromMeshVertices(*mesh);
    context.data.has_normals = true;
    if (inPiecesAtTheSmallestSize(*mesh, context.min_size_mm)) {
      // Its vertices go through the chain as a cloud, their normals on the side the mesh gave.
      if (!context.viewpoint.position) context.viewpoint.position = viewpointFromFileNormals(*context.data.cloud);
    } else {
      context.data.mesh = mesh;
    }
  } else if (scan.has_normals) {
    if (context.viewpoint.position) {
      context.data.cloud = filters::orientNormalsToward(*scan.cloud, *context.viewpoint.position);
    } else {
      // Kept as they are; the point on their side is for stages that estimate normals again.
      context.viewpoint = {viewpointFromFileNormals(*scan.cloud), "file normals"};
    }
  }
  context.scan_noise_mm = filters::scanWhiteNoise(*context.data.cloud);
  log::detail("the scan's white noise: " + std::to_string(context.scan_noise_mm) + " mm (off its neighbours' plane)");
  if (const auto& at = context.viewpoint.position)
    log::info("outside: facing the viewpoint " + pointText(at->x(), at->y(), at->z()) + " from " + context.viewpoint.source);
  else if (!context.viewpoint.source.empty())
    log::info("outside: as given by the " + context.viewpoint.source);
  else
    log::info("outside: no viewpoint, normals or winding in the input; the normals stage will read the panel's crown");
}

// Moves `from` to `to`, replacing a previous run's folder there.
void commitFolder(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (fs::exists(to, ec)) {
    const fs::path old = to.string() + ".old-" + std::to_string(::getpid());
    fs::rename(to, old, ec);
    if (ec) throw InputError(to.string(), "cannot replace the previous output: " + ec.message());
    fs::rename(from, to, ec);
    if (ec) {
      fs::rename(old, to);
      throw InputError(to.string(), "cannot write the output folder: " + ec.message());
    }
    fs::remove_all(old, ec);
    return;
  }
  fs::rename(from, to, ec);
  if (ec) throw InputError(to.string(), "cannot write the output folder: " + ec.message());
}

// --panel: the seed of every filters.panel stage; a chain without one cannot honour it.
void applyPanelSeed(Chain& chain, const Eigen::Vector3f& seed) {
  bool found = false;
  for (auto& stage : chain.stages)
    if (stage.type == "filters.panel") {
      stage.params.set("seed", std::vector<double>{seed.x(), seed.y(), seed.z()});
      found = true;
    }
  if (!found) throw InputError("--panel", "the chain has no filters.panel stage to take the seed point");
}

// Reads the scan in --units, or in the units its header states when --units was not given,
// and refuses it when its size or spacing cannot be in those units (unit_plausibility.h).
io::Scan readScanInItsUnits(const ScanRunOptions& options) {
  io::ScanReadOptions read_options;
  read_options.unit_scale = options.unit_scale;
  std::string units_source = options.units_given ? "--units " + options.units_name : "millimetres (the default)";
  if (const auto stated = io::readStatedUnits(options.input)) {
    if (!options.units_given) {
      read_options.unit_scale = stated->mm_per_unit;
      units_source = "the file's units (" + stated->name + ")";
      log::info(options.input + ": the header states the units: " + stated->name);
    } else if (stated->mm_per_unit != options.unit_scale) {
      log::warn(options.input + ": the header states " + stated->name + "; --units " + options.units_name + " overrides it");
    }
  }
  io::Scan scan = io::readScan(options.input, read_options);
  checkUnitsPlausible(*scan.cloud, options.input, options.min_size_mm, read_options.unit_scale, units_source);
  return scan;
}

}  // namespace

fs::path defaultOutputDir(const std::string& input) { return fs::path("out") / fs::path(input).stem(); }

void checkSizeRange(double min_size_mm, double max_size_mm) {
  if (!std::isfinite(min_size_mm) || min_size_mm <= 0.0) throw InputError("--min-size", "must be a positive number of mm");
  if (!std::isfinite(max_size_mm) || max_size_mm <= 0.0) throw InputError("--max-size", "must be a positive number of mm");
  if (min_size_mm > max_size_mm)
    throw InputError("--min-size", "is larger than --max-size (" + std::to_string(min_size_mm) + " > " +
                                       std::to_string(max_size_mm) + ")");
}

ScanRunResult runScan(const ScanRunOptions& options) {
  // Until input and chain are known to be good, messages are held back (see log::hold).
  // If anything throws before release, the held messages are dropped: the error alone is
  // printed. After release() the guard has nothing left to drop.
  struct HoldLog {
    HoldLog() { log::hold(); }
    ~HoldLog() { log::discardHeld(); }
  } hold_log;
  checkSizeRange(options.min_size_mm, options.max_size_mm);
  Chain chain = options.config_path ? loadChainFile(*options.config_path)
                                    : loadChainText(defaultChainYaml(), "<built-in default chain>");
  for (const auto& assignment : options.overrides) applyOverride(chain, assignment);
  if (options.panel_seed) applyPanelSeed(chain, *options.panel_seed);

  io::Scan scan = readScanInItsUnits(options);
  {
    std::ostringstream os;
    os << "read " << options.input << ": " << scan.cloud->size() << " points";
    if (scan.mesh) os << ", " << scan.mesh->triangles.size() << " triangles";
    if (scan.has_normals) os << ", with normals";
    if (scan.dropped_nonfinite) os << "; dropped " << scan.dropped_nonfinite << " non-finite points";
    if (scan.dropped_faces) os << " and " << scan.dropped_faces << " faces";
    log::info(os.str());
  }

  RunContext context;
  context.input_path = options.input;
  context.min_size_mm = options.min_size_mm;
  context.max_size_mm = options.max_size_mm;
  prepareInput(scan, options, context);
  const bool input_is_mesh = static_cast<bool>(context.data.mesh);
  if (input_is_mesh) log::info("input is a mesh: stages that build a mesh are skipped");
  validateChain(chain, context.data.available());
  if (options.max_memory_bytes) {  // --max-memory: refused up front rather than killed half-way
    std::vector<std::string> types;
    for (const auto& stage : chain.stages)
      if (!(input_is_mesh && stage.info && stage.info->skip_for_mesh_input)) types.push_back(stage.type);
    const std::uint64_t needed = estimateRunBytes(context.data.cloud->size(), input_is_mesh, types);
    if (needed > options.max_memory_bytes)
      throw InputError(options.input, std::to_string(context.data.cloud->size()) + " points need about " +
                                          formatBytes(needed) + " (estimate), more than --max-memory " +
                                          formatBytes(options.max_memory_bytes));
  }

  const fs::path final_dir = options.output_dir ? fs::path(*options.output_dir) : defaultOutputDir(options.input);
  std::error_code ec;
  if (fs::exists(final_dir, ec) && !fs::is_directory(final_dir, ec))
    throw InputError(final_dir.string(), "exists and is not a folder");
  const fs::path parent = final_dir.has_parent_path() ? final_dir.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (const int swept = sweepStaleTemporaries(parent))
    log::detail("removed " + std::to_string(swept) + " unfinished output folder(s) of stopped runs in " + parent.string());
  TemporaryOutput tmp(temporaryPathFor(final_dir));
  const fs::path& tmp_dir = tmp.path();
  fs::remove_all(tmp_dir, ec);
  if (!fs::create_directory(tmp_dir, ec)) throw InputError(parent.string(), "cannot create the output folder: " + ec.message());
  context.output_dir = tmp_dir;
  log::release();

  const auto records = runChain(chain, context, input_is_mesh);
  report::ReportContents contents;
  contents.input = options.input;
  if (context.data.deformations) contents.deformations = *context.data.deformations;
  if (context.data.rejected) contents.rejected = *context.data.rejected;
  for (const auto& r : records) {
    nlohmann::json stage = {{"name", r.type}, {"ms", r.ms}, {"in", r.in}, {"out", r.out}};
    if (r.name != r.type) stage["tag"] = r.name;
    if (r.skipped) stage["skipped"] = r.skip_reason;
    for (const auto& [key, value] : r.extra.items())
      if (!stage.contains(key)) stage[key] = value;
    contents.stages.push_back(stage);
  }
  contents.extra["chain"] = chain.source;
  contents.extra["operator"] = {{"min_size_mm", options.min_size_mm}, {"max_size_mm", options.max_size_mm}};
  if (context.viewpoint.position)
    contents.extra["viewpoint"] = {context.viewpoint.position->x(), context.viewpoint.position->y(), context.viewpoint.position->z()};
  contents.extra["viewpoint_source"] = context.viewpoint.source;
  contents.extra["files"] = context.written_files;
  ScanRunResult result;
  result.report = report::makeReport(contents);
  report::writeJsonFile((tmp_dir / "report.json").string(), result.report);
  tmp.commit([&] { commitFolder(tmp_dir, final_dir); });
  result.output_dir = final_dir;
  return result;
}

}  // namespace dingdent::pipeline
