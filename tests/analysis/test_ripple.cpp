// analysis::RippleFit and the surface.ripple stage: a scanner's ripple is one plane wave
// across the panel, found and taken out; a deformation or a design line is not a ripple.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "dented_grid.h"
#include "dingdent/analysis/ripple_fit.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/chain_runner.h"
#include "dingdent/pipeline/run_context.h"

using namespace dingdent;

namespace {
constexpr int kGrid = 241;          // vertices per side
constexpr float kSpacing = 0.5f;    // mm: a 120 mm panel
constexpr double kWavelength = 30.0, kDirectionDeg = 30.0, kAmplitude = 0.4;

// A flat noisy panel with a 20 mm / 1 mm dent at (60, 60), a 30 mm ripple at 30 degrees when
// `ripple`, and a soft design line along y = 90 when `line`.
geometry::TriangleMesh::Ptr panel(bool ripple, bool line = false) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(
      test::makeDeformedGrid(kGrid, kSpacing, {{60.0f, 60.0f, 20.0f, -1.0f}}, 0.02f, 11));
  const double a = kDirectionDeg * M_PI / 180.0, k = 2.0 * M_PI / kWavelength;
  for (auto& v : mesh->vertices) {
    if (ripple) v.z() += static_cast<float>(kAmplitude * std::sin(k * (std::cos(a) * v.x() + std::sin(a) * v.y()) + 0.7));
    if (line) v.z() += static_cast<float>(0.6 * std::exp(-std::pow((v.y() - 90.0) / 3.0, 2)));
  }
  return mesh;
}

// Flat panel: its heights are its residuals from the reference.
analysis::RippleFitResult fitHeights(const geometry::TriangleMesh::Ptr& mesh) {
  std::vector<double> heights;
  for (const auto& v : mesh->vertices) heights.push_back(v.z());
  analysis::RippleFit fit;
  fit.setInputMesh(mesh);
  fit.setResiduals(&heights);
  fit.setWavelengthRange(5.0, 200.0);
  return fit.compute();
}

// The standard deviation of the heights within `outer` mm of (60, 60) but beyond `inner`.
double spreadAround(const geometry::TriangleMesh& mesh, double inner, double outer) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (const auto& v : mesh.vertices) {
    const double r = std::hypot(v.x() - 60.0, v.y() - 60.0);
    if (r < inner || r > outer) continue;
    sum += v.z();
    sum2 += double(v.z()) * v.z();
    ++n;
  }
  return std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
}
}  // namespace

TEST(RippleFit, FindsTheOnePlaneWaveAcrossThePanel) {
  const auto r = fitHeights(panel(true));
  ASSERT_TRUE(r.found) << r.sigma_before << " -> " << r.sigma_after;
  EXPECT_NEAR(r.wave.wavelength(), kWavelength, 0.03 * kWavelength);
  // The principal axes of a square are any two: compare the wave's direction in the world.
  const Eigen::Vector3d k = r.wave.k.x() * r.wave.e0 + r.wave.k.y() * r.wave.e1;
  const double world = std::fmod(std::atan2(k.y(), k.x()) * 180.0 / M_PI + 360.0, 180.0);
  EXPECT_NEAR(world, kDirectionDeg, 2.0);
  EXPECT_NEAR(r.wave.amplitude(), kAmplitude, 0.1 * kAmplitude);
  EXPECT_LT(r.sigma_after, 0.2 * r.sigma_before);
}

TEST(RippleFit, ADentAndADesignLineAreNoRipple) {
  const auto r = fitHeights(panel(false, true));
  EXPECT_FALSE(r.found) << r.wave.amplitude() << " mm at " << r.wave.wavelength() << " mm: " << r.sigma_before << " -> "
                        << r.sigma_after;
}

TEST(RippleStage, TakesTheRippleOutOfTheMeshAndKeepsTheDent) {
  auto run = [](const geometry::TriangleMesh::Ptr& mesh) {
    pipeline::RunContext context;
    context.input_path = "grid.ply";
    context.data.mesh = mesh;
    context.min_size_mm = 10.0;
    context.max_size_mm = 40.0;
    const auto records = pipeline::runChain(pipeline::loadChainText("- type: surface.ripple\n", "r.yaml"), context, false);
    return std::make_pair(context.data.mesh, records[0].extra);
  };
  const auto rippled = panel(true);
  const auto [cleaned, report] = run(rippled);
  EXPECT_TRUE(report["found"].get<bool>());
  // Around the dent the ripple (0.28 mm rms) is gone, down to about the noise (0.02 mm).
  EXPECT_GT(spreadAround(*rippled, 15, 40), 0.25);
  EXPECT_LT(spreadAround(*cleaned, 15, 40), 0.04);
  // The dent keeps its depth: its bottom below the ring around it.
  auto depth = [](const geometry::TriangleMesh& m) {
    double bottom = 1e9, ring = 0.0;
    int n = 0;
    for (const auto& v : m.vertices) {
      const double r = std::hypot(v.x() - 60.0, v.y() - 60.0);
      if (r < 1.0) bottom = std::min(bottom, double(v.z()));
      if (r > 12.0 && r < 14.0) {
        ring += v.z();
        ++n;
      }
    }
    return ring / n - bottom;
  };
  EXPECT_NEAR(depth(*cleaned), depth(*panel(false)), 0.1);
  // A panel without ripple is left as it is.
  const auto plain = panel(false, true);
  const auto [same, plain_report] = run(plain);
  EXPECT_FALSE(plain_report["found"].get<bool>());
  EXPECT_EQ(same, plain);
}
