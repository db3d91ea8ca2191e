#include "viz_test_support.h"

#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include <cstdlib>
#include <fstream>

#include "dented_grid.h"
#include "dingdent/io/scan_writer.h"
#include "dingdent/pipeline/scan_run.h"
#include "dingdent/viz/display.h"
#include "dingdent/viz/virtual_display.h"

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

bool ensureDisplay(std::string* why) {
  static viz::VirtualDisplay* xvfb = nullptr;  // lives until the program ends
  if (viz::probeDisplay().usable) return true;
  if (!xvfb) {
    xvfb = new viz::VirtualDisplay();
    if (!xvfb->start()) {
      *why = xvfb->problem();
      return false;
    }
    std::atexit([] { xvfb->stop(); });
  }
  const auto status = viz::probeDisplay();
  if (!status.usable) *why = status.problem;
  return status.usable;
}

std::array<int, 3> Png::at(int col, int row) const {
  const std::size_t i = (static_cast<std::size_t>(row) * width + col) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Png readPng(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return decodePng(std::string(std::istreambuf_iterator<char>(in), {}));
}

Png decodePng(const std::string& bytes) {
  Png png;
  if (bytes.size() < 8) return png;
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  reader->SetMemoryBuffer(bytes.data());
  reader->SetMemoryBufferLength(bytes.size());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  png.width = dims[0];
  png.height = dims[1];
  const int comps = image->GetNumberOfScalarComponents();
  png.rgb.resize(static_cast<std::size_t>(png.width) * png.height * 3);
  for (int row = 0; row < png.height; ++row)
    for (int col = 0; col < png.width; ++col)
      for (int k = 0; k < 3; ++k)
        png.rgb[(static_cast<std::size_t>(row) * png.width + col) * 3 + k] = static_cast<unsigned char>(
            image->GetScalarComponentAsDouble(col, png.height - 1 - row, 0, std::min(k, comps - 1)));
  return png;
}

}  // namespace dingdent::test
