#include "viz_test_support.h"

#include "dented_grid.h"
#include "dingdent/io/scan_writer.h"
#include "dingdent/pipeline/scan_run.h"

namespace dingdent::test {
namespace fs = std::filesystem;

namespace {
const char* kChain = R"(pipeline:
  - type: analysis.octree
  - type: segmentation.blobs
  - type: classification.weighted
  - type: classification.bounds
  - type: writers.ply
    filename: mesh.ply
)";

struct KnownRun {
  TempDir dir;
  fs::path run_dir;
  KnownRun() {
    // 120 x 120 mm, 0.75 mm spacing: a dent (24 mm, 1.5 deep) and a ding (20 mm, 1.2 high).
    const auto mesh = makeDeformedGrid(161, 0.75f, {{40, 40, 24, -1.5f}, {82, 78, 20, 1.2f}}, 0.01f);
    io::writeMesh((dir / "panel.ply").string(), mesh);
    writeTextFile(dir / "chain.yaml", kChain);
    pipeline::ScanRunOptions options;
    options.input = (dir / "panel.ply").string();
    options.config_path = (dir / "chain.yaml").string();
    options.output_dir = (dir / "run").string();
    options.viewpoint = Eigen::Vector3f(60, 60, 500);
    options.min_size_mm = 10;
    options.max_size_mm = 40;
    run_dir = pipeline::runScan(options).output_dir;
  }
};
KnownRun& known() {
  static KnownRun k;
  return k;
}
}  // namespace

const fs::path& knownRunDir() { return known().run_dir; }

std::shared_ptr<viz::RunFolder> knownRun() {
  return std::make_shared<viz::RunFolder>(viz::loadRunFolder(knownRunDir()));
}

}  // namespace dingdent::test
