// What readScan does to what the parsers return: non-finite points dropped and counted,
// faces remapped, the normals policy, range checks, unit scale.
#include <cmath>
#include <limits>

#include "dingdent/io/scan_reader.h"
#include "test_io_helpers.h"

namespace dingdent::test {
namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

TEST(ReadValidation, NonFinitePointsInXyzAreDroppedAndCounted) {
  TempDir dir;
  const std::string text = "1 2 3\nnan 0 0\n4 5 6\n0 inf 0\n0 0 -inf\n7 8 9\n";
  const io::Scan scan = io::readScan(writeFile(dir, "p.xyz", text));
  EXPECT_EQ(scan.dropped_nonfinite, 3u);
  expectSamePoints({{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}, scan);
}

TEST(ReadValidation, NonFinitePointsInBinaryPcdAreDropped) {
  TempDir dir;
  TestPoints t = samplePoints();
  t.points[1].y() = kNaN;
  t.points[3].z() = kInf;
  const io::Scan scan = io::readScan(writeFile(dir, "p.pcd", pcdBinary(t)));
  EXPECT_EQ(scan.dropped_nonfinite, 2u);
  expectSamePoints({t.points[0], t.points[2], t.points[4]}, scan);
  EXPECT_TRUE(scan.has_normals);
  EXPECT_FLOAT_EQ((*scan.cloud)[2].normal_z, 0.8f) << "normals stay with their points";
}

TEST(ReadValidation, NanTokensInAsciiPcdAreDropped) {
  TempDir dir;
  TestPoints t = samplePoints();
  t.normals.clear();
  std::string text = pcdAscii(t);
  const std::size_t line2 = text.find("1.5 0 0.25");
  ASSERT_NE(line2, std::string::npos);
  text.replace(line2, 10, "nan nan nan");
  const io::Scan scan = io::readScan(writeFile(dir, "n.pcd", text));
  EXPECT_EQ(scan.dropped_nonfinite, 1u);
  expectSamePoints({t.points[0], t.points[2], t.points[3], t.points[4]}, scan);
}

TEST(ReadValidation, MeshFacesAreRemappedPastDroppedVertices) {
  TempDir dir;
  TestPoints t = samplePoints();
  t.normals.clear();
  t.points[3].x() = kNaN;  // used by face 1 only
  const io::Scan scan = io::readScan(writeFile(dir, "m.ply", plyBinary(t)));
  EXPECT_EQ(scan.dropped_nonfinite, 1u);
  EXPECT_EQ(scan.dropped_faces, 1u);
  ASSERT_TRUE(scan.mesh);
  ASSERT_EQ(scan.mesh->vertices.size(), 4u);
  // Face {0,1,2} stays, the quad {0,2,4,1} becomes {0,2,3},{0,3,1} after the remap 4 -> 3.
  const std::vector<Eigen::Vector3i> expected = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}};
  EXPECT_EQ(scan.mesh->triangles, expected);
  EXPECT_TRUE(scan.mesh->vertices[3].isApprox(t.points[4]));
  EXPECT_EQ(scan.cloud->size(), 4u);
}

TEST(ReadValidation, NonFiniteVerticesInStlAndObjAreDroppedWithTheirFaces) {
  TempDir dir;
  TestPoints t = samplePoints();
  t.normals.clear();
  t.points[3] = Eigen::Vector3f(kNaN, 1.0f, 1.0f);  // used by triangle {1,3,2} only
  const io::Scan stl = io::readScan(writeFile(dir, "n.stl", stlBinary(t)));
  EXPECT_EQ(stl.dropped_nonfinite, 1u);
  EXPECT_EQ(stl.dropped_faces, 1u);
  ASSERT_TRUE(stl.mesh);
  EXPECT_EQ(stl.mesh->triangles.size(), 3u);
  EXPECT_EQ(stl.mesh->vertices.size(), 4u);
  // VTK's OBJ parser garbles "nan" and "inf" silently (it shifts the other values), so such
  // an OBJ file is rejected rather than read wrong.
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expectInputError(writeFile(dir, "n.obj", objText(t)), "'nan' is not a finite number");
  expectInputError(writeFile(dir, "i.obj", v + "v inf 1 1\nf 1 2 3\n"), ":4");
  expectInputError(writeFile(dir, "h.obj", v + "v 0x10 1 1\nf 1 2 3\n"), "'0x10' is not a number");
  expectInputError(writeFile(dir, "b.obj", v + "v 1e39 1 1\nf 1 2 3\n"), "coordinates out of range");
  expectInputError(writeFile(dir, "s.obj", v + "v 1 1\nf 1 2 3\n"), "needs 3 numbers");
  expectInputError(writeFile(dir, "vn.obj", v + "vn nan 0 1\nf 1//1 2//1 3//1\n"), "not a finite number");
}

TEST(ReadValidation, DegenerateFacesAreDroppedAndCounted) {
  TempDir dir;
  TestPoints t = samplePoints();
  t.normals.clear();
  t.faces = {{0, 1, 2}, {1, 1, 3}, {2, 3, 2}};
  const io::Scan scan = io::readScan(writeFile(dir, "m.ply", plyAscii(t)));
  EXPECT_EQ(scan.dropped_faces, 2u);
  ASSERT_TRUE(scan.mesh);
  EXPECT_EQ(scan.mesh->triangles.size(), 1u);
}

TEST(ReadValidation, AllNonFiniteIsNoFinitePoints) {
  TempDir dir;
  expectInputError(writeFile(dir, "n.xyz", "nan nan nan\ninf 0 0\n"), "no finite points");
}

TEST(ReadValidation, FewBadNormalsDropThosePointsOnly) {
  TempDir dir;
  std::string text;
  for (int i = 0; i < 200; ++i) text += std::to_string(i) + " 0 0 0 0 1\n";
  text += "500 0 0 0 0 0\n";   // zero normal
  text += "501 0 0 nan 0 1\n"; // non-finite normal
  const io::Scan scan = io::readScan(writeFile(dir, "n.xyz", text));
  EXPECT_TRUE(scan.has_normals);
  EXPECT_EQ(scan.cloud->size(), 200u);
  EXPECT_EQ(scan.dropped_nonfinite, 2u);
  for (const auto& p : *scan.cloud) EXPECT_FLOAT_EQ(p.normal_z, 1.0f);
}

TEST(ReadValidation, FewBadNormalsInAMeshAreRepairedFromTheFaces) {
  TempDir dir;
  // A 25 x 25 grid in z = 0 (625 vertices, CCW from +z) with normals (0,0,1), one of them
  // zero, one NaN, and one isolated extra vertex with a zero normal.
  const geometry::TriangleMesh grid = makeGridMesh(25, 1.0f);
  TestPoints t;
  t.points = grid.vertices;
  t.normals.assign(t.points.size(), Eigen::Vector3f(0, 0, 1));
  t.normals[7] = Eigen::Vector3f::Zero();
  t.normals[312] = Eigen::Vector3f(kNaN, 0, 1);
  t.points.emplace_back(50.f, 50.f, 50.f);
  t.normals.emplace_back(0.f, 0.f, 0.f);
  for (const auto& tri : grid.triangles) t.faces.push_back({tri[0], tri[1], tri[2]});
  const io::Scan scan = io::readScan(writeFile(dir, "m.ply", plyBinary(t)));
  EXPECT_TRUE(scan.has_normals);
  EXPECT_EQ(scan.dropped_nonfinite, 1u) << "only the isolated vertex has no face to take a normal from";
  EXPECT_EQ(scan.dropped_faces, 0u);
  ASSERT_TRUE(scan.mesh);
  ASSERT_EQ(scan.mesh->vertices.size(), 625u);
  EXPECT_EQ(scan.mesh->triangles.size(), grid.triangles.size());
  EXPECT_TRUE(scan.mesh->vertex_normals[7].isApprox(Eigen::Vector3f(0, 0, 1)));
  EXPECT_TRUE(scan.mesh->vertex_normals[312].isApprox(Eigen::Vector3f(0, 0, 1)));
  EXPECT_FLOAT_EQ((*scan.cloud)[312].normal_z, 1.0f);
}

TEST(ReadValidation, ManyBadNormalsMeanNoNormals) {
  TempDir dir;
  std::string text;
  for (int i = 0; i < 10; ++i) text += std::to_string(i) + (i % 2 ? " 0 0 0 0 1\n" : " 0 0 0 0 0\n");
  const io::Scan scan = io::readScan(writeFile(dir, "n.xyz", text));
  EXPECT_FALSE(scan.has_normals);
  EXPECT_EQ(scan.cloud->size(), 10u) << "every point is kept";
  EXPECT_EQ(scan.dropped_nonfinite, 0u);
  for (const auto& p : *scan.cloud) EXPECT_FLOAT_EQ(p.normal_z, 0.0f);
}

TEST(ReadValidation, ManyBadNormalsInAMeshLeaveTheMeshWithoutNormals) {
  TempDir dir;
  TestPoints t = samplePoints();
  t.normals[0] = Eigen::Vector3f(kNaN, 0, 0);
  const io::Scan scan = io::readScan(writeFile(dir, "m.ply", plyBinary(t)));
  EXPECT_FALSE(scan.has_normals);
  ASSERT_TRUE(scan.mesh);
  EXPECT_FALSE(scan.mesh->hasVertexNormals());
  EXPECT_EQ(scan.mesh->triangles.size(), 4u);
}

TEST(ReadValidation, HugeCoordinatesAreRejected) {
  TempDir dir;
  expectInputError(writeFile(dir, "h.xyz", "1 2 3\n1e16 0 0\n"), "coordinates out of range");
  TestPoints t = samplePoints();
  t.points[2].z() = -3e20f;
  expectInputError(writeFile(dir, "h.pcd", pcdBinary(t)), "coordinates out of range");
  expectInputError(writeFile(dir, "h.ply", plyBinary(t)), "coordinates out of range");
  expectInputError(writeFile(dir, "big.xyz", "1 2 1e400\n"), "coordinates out of range");
}

TEST(ReadValidation, HugeDoublesInBinaryFilesAreOutOfRangeNotInfinite) {
  TempDir dir;
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                    "property double z\nend_header\n";
  for (double v : {1.0, 2.0, 3.0, 1e300, 0.0, 0.0}) putBytes<double>(ply, v);
  expectInputError(writeFile(dir, "d.ply", ply), "coordinates out of range");
}

TEST(ReadValidation, UnitScaleAppliesToPointsAndMeshNotNormals) {
  TempDir dir;
  const auto path = writeFile(dir, "m.ply", plyBinary(samplePoints()));
  io::ScanReadOptions opt;
  opt.unit_scale = 1000.0;
  const io::Scan scan = io::readScan(path, opt);
  std::vector<Eigen::Vector3f> scaled;
  for (const auto& p : samplePoints().points) scaled.push_back(p * 1000.0f);
  expectSamePoints(scaled, scan, 1e-3f);
  ASSERT_TRUE(scan.mesh);
  EXPECT_TRUE(scan.mesh->vertices[4].isApprox(Eigen::Vector3f(-3000.f, 1000.f, 4750.f)));
  EXPECT_FLOAT_EQ((*scan.cloud)[3].normal_x, 0.6f);
  EXPECT_TRUE(scan.mesh->vertex_normals[3].isApprox(Eigen::Vector3f(0.6f, 0.8f, 0.f)));
  opt.unit_scale = 0.5;
  EXPECT_FLOAT_EQ((*io::readScan(writeFile(dir, "p.xyz", "4 6 8\n"), opt).cloud)[0].y, 3.0f);
}

TEST(ReadValidation, InvalidUnitScaleIsAnInputError) {
  TempDir dir;
  const auto path = writeFile(dir, "p.xyz", "1 2 3\n");
  io::ScanReadOptions opt;
  opt.unit_scale = 0.0;
  expectInputError(path, "unit scale", opt);
  opt.unit_scale = -1.0;
  expectInputError(path, "unit scale", opt);
  opt.unit_scale = std::nan("");
  expectInputError(path, "unit scale", opt);
}

}  // namespace
}  // namespace dingdent::test
