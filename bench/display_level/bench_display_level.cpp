// The display level of detail (viz/display_level.h) on grid panels of 1 M and 10 M triangles:
// how long clustering takes, how many triangles it keeps, and how long a snapshot frame takes
// drawing the level of detail versus the full mesh (a re-render with the scene built: the
// camera set, the frame drawn, read back and PNG-encoded; software OpenGL under Xvfb).
//
//   xvfb-run -a bench_display_level [--sizes 1,10] [--limit 3000000] [--full-up-to 2]
//
// --full-up-to: also time the full mesh up to this many million triangles (the full 10 M mesh
// takes minutes per frame in software OpenGL).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "dingdent/viz/display.h"
#include "dingdent/viz/display_level.h"
#include "dingdent/viz/snapshot.h"

using namespace dingdent;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A square grid of about `triangles` triangles at 0.5 mm with one 30 mm dent, 1 mm deep.
std::shared_ptr<geometry::TriangleMesh> grid(std::size_t triangles) {
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(triangles) / 2.0))) + 1;
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices.reserve(static_cast<std::size_t>(n) * n);
  const float h = 0.5f, c = 0.5f * h * static_cast<float>(n - 1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = h * i, y = h * j, r = std::hypot(x - c, y - c);
      const float z = r < 15.0f ? -0.5f * (1.0f + std::cos(static_cast<float>(M_PI) * r / 15.0f)) : 0.0f;
      mesh->vertices.emplace_back(x, y, z);
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, d = a + n, e = d + 1;
      mesh->triangles.emplace_back(a, b, e);
      mesh->triangles.emplace_back(a, e, d);
    }
  return mesh;
}

double frameSeconds(const std::shared_ptr<geometry::TriangleMesh>& mesh, std::size_t limit, double* build) {
  auto run = std::make_shared<viz::RunFolder>();
  run->report = {{"deformations", nlohmann::json::array()}};
  run->mesh = mesh;
  run->vertex_s.assign(mesh->vertices.size(), 0.0f);
  for (std::size_t i = 0; i < mesh->vertices.size(); ++i) run->vertex_s[i] = -mesh->vertices[i].z();
  viz::SnapshotRenderer renderer;
  renderer.setInputRun(run);
  renderer.setSize(1600, 1000);
  renderer.setDisplayTriangleLimit(limit);
  auto t0 = std::chrono::steady_clock::now();
  renderer.renderPng();
  *build = seconds(t0);
  t0 = std::chrono::steady_clock::now();
  renderer.renderPng();
  return seconds(t0);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes{1, 10};
  std::size_t limit = 3000000;
  double full_up_to = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--sizes")) {
      sizes.clear();
      std::stringstream ss(argv[i + 1]);
      for (std::string item; std::getline(ss, item, ',');) sizes.push_back(std::stod(item));
    } else if (!std::strcmp(argv[i], "--limit")) {
      limit = std::stoul(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--full-up-to")) {
      full_up_to = std::stod(argv[i + 1]);
    }
  }
  const bool display = viz::probeDisplay().usable;
  std::printf("%-10s %12s %12s %10s %12s %12s %12s\n", "triangles", "lod_tris", "cluster_s", "lod_build", "lod_frame_s",
              "full_build", "full_frame_s");
  for (double m : sizes) {
    const auto mesh = grid(static_cast<std::size_t>(m * 1e6));
    auto t0 = std::chrono::steady_clock::now();
    const viz::DisplayLevel level = viz::makeDisplayLevel(*mesh, limit);
    const double cluster = seconds(t0);
    double lod_build = NAN, lod_frame = NAN, full_build = NAN, full_frame = NAN;
    if (display) {
      lod_frame = frameSeconds(mesh, limit, &lod_build);
      if (m <= full_up_to) full_frame = frameSeconds(mesh, mesh->triangles.size(), &full_build);
    }
    std::printf("%-10zu %12zu %12.2f %10.2f %12.3f %12.2f %12.3f\n", mesh->triangles.size(),
                level.reduced ? level.mesh.triangles.size() : mesh->triangles.size(), cluster, lod_build, lod_frame, full_build,
                full_frame);
  }
  if (!display) std::printf("(no display: frame times need xvfb-run -a)\n");
  return 0;
}
