// dingdent reconstruct INPUT OUTPUT.ply [--radii ... | --radius-factors ...], end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/io/scan_reader.h"
#include "test_support.h"

namespace dingdent {
namespace {
using test::runCommand;

// A gently curved 40 x 30 mm sheet on a 1 mm grid, x y z only (no normals).
std::string sheetXyz() {
  std::ostringstream os;
  for (int j = 0; j <= 30; ++j)
    for (int i = 0; i <= 40; ++i) os << i << ' ' << j << ' ' << 0.002 * (i - 20) * (i - 20) << '\n';
  return os.str();
}

std::string bin() { return test::dingdentBinary().string(); }

TEST(ReconstructCommand, MeshesACloudWithoutNormals) {
  test::TempDir dir;
  test::writeTextFile(dir / "sheet.xyz", sheetXyz());
  const auto r = runCommand(bin() + " reconstruct " + (dir / "sheet.xyz").string() + " " + (dir / "sheet.ply").string() +
                            " --viewpoint 20,15,500");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("triangles"), std::string::npos) << r.out;
  const io::Scan mesh = io::readScan((dir / "sheet.ply").string());
  ASSERT_TRUE(mesh.mesh);
  const auto topo = geometry::analyzeTopology(*mesh.mesh);
  EXPECT_EQ(topo.triangles, 2u * 40u * 30u);
  EXPECT_EQ(topo.non_manifold_edges, 0u);
  // Normals face the viewpoint above (+z), so the triangles wind counter-clockwise from +z.
  for (std::size_t t = 0; t < mesh.mesh->triangles.size(); ++t) ASSERT_GT(mesh.mesh->faceNormalScaled(t).z(), 0.0f);
}

TEST(ReconstructCommand, ExplicitRadiiAndFactors) {
  test::TempDir dir;
  test::writeTextFile(dir / "sheet.xyz", sheetXyz());
  const std::string io = " " + (dir / "sheet.xyz").string() + " " + (dir / "out.ply").string() + " --viewpoint 0,0,500";
  EXPECT_EQ(runCommand(bin() + " reconstruct" + io + " --radii 0.8,2").exit_code, 0);
  EXPECT_EQ(runCommand(bin() + " reconstruct" + io + " --radius-factors 1,2.5").exit_code, 0);
  const auto both = runCommand(bin() + " reconstruct" + io + " --radii 1 --radius-factors 2");
  EXPECT_EQ(both.exit_code, 2);
  const auto tiny = runCommand(bin() + " reconstruct" + io + " --radii 0.05");
  EXPECT_EQ(tiny.exit_code, 2);
  EXPECT_NE(tiny.err.find("no triangle"), std::string::npos) << tiny.err;
  const auto negative = runCommand(bin() + " reconstruct" + io + " --radii=-1");
  EXPECT_EQ(negative.exit_code, 2);
  const auto missing = runCommand(bin() + " reconstruct " + (dir / "nope.xyz").string() + " " + (dir / "o.ply").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.signal, 0);
}

}  // namespace
}  // namespace dingdent
