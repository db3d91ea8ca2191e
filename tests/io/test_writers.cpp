// Writers: every format round-trips through readScan; failures are InputErrors naming the
// path; the PLY mesh writer's extras land in the file.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>

#include "dingdent/io/scan_reader.h"
#include "dingdent/io/scan_writer.h"
#include "test_io_helpers.h"

namespace dingdent::test {
namespace {

Cloud sampleCloud() {
  Cloud cloud;
  const TestPoints t = samplePoints();
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    pcl::PointNormal p;
    p.x = t.points[i].x(); p.y = t.points[i].y(); p.z = t.points[i].z();
    p.normal_x = t.normals[i].x(); p.normal_y = t.normals[i].y(); p.normal_z = t.normals[i].z();
    p.curvature = 0.0f;
    cloud.push_back(p);
  }
  // Values that need all of a float's digits.
  pcl::PointNormal q;
  q.x = 1.0f / 3.0f; q.y = -123456.789f; q.z = 1e-7f;
  q.normal_x = 0.0f; q.normal_y = std::sqrt(0.5f); q.normal_z = -std::sqrt(0.5f);
  q.curvature = 0.0f;
  cloud.push_back(q);
  return cloud;
}

geometry::TriangleMesh sampleMesh(bool normals) {
  geometry::TriangleMesh mesh = makeGridMesh(4, 2.5f);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) mesh.vertices[i].z() = 0.1f * float(i % 5) + 1.0f / 7.0f;
  if (normals)
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      mesh.vertex_normals.push_back(Eigen::Vector3f(0.1f * float(i % 3), 0.2f, 1.0f).normalized());
  return mesh;
}

void expectCloudRoundTrip(const std::string& path, bool with_normals) {
  const Cloud cloud = sampleCloud();
  io::writeCloud(path, cloud, with_normals);
  const io::Scan scan = io::readScan(path);
  std::vector<Eigen::Vector3f> expected;
  for (const auto& p : cloud) expected.emplace_back(p.x, p.y, p.z);
  expectSamePoints(expected, scan);  // exact: binary, or 9 significant digits
  EXPECT_EQ(scan.has_normals, with_normals) << path;
  EXPECT_FALSE(scan.mesh);
  if (with_normals) {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      EXPECT_EQ((*scan.cloud)[i].normal_x, cloud[i].normal_x) << i;
      EXPECT_EQ((*scan.cloud)[i].normal_y, cloud[i].normal_y) << i;
      EXPECT_EQ((*scan.cloud)[i].normal_z, cloud[i].normal_z) << i;
    }
  }
}

TEST(WriteCloud, RoundTripEveryFormatWithAndWithoutNormals) {
  TempDir dir;
  for (const char* name : {"c.ply", "c.pcd", "c.xyz", "c.txt"})
    for (const bool normals : {false, true}) {
      SCOPED_TRACE(std::string(name) + (normals ? " with normals" : " without normals"));
      expectCloudRoundTrip((dir / ((normals ? "n" : "p") + std::string(name))).string(), normals);
    }
}

TEST(WriteCloud, PlyAndPcdAreBinary) {
  TempDir dir;
  io::writeCloud((dir / "c.ply").string(), sampleCloud(), true);
  io::writeCloud((dir / "c.pcd").string(), sampleCloud(), false);
  EXPECT_NE(readTextFile(dir / "c.ply").find("format binary_little_endian"), std::string::npos);
  EXPECT_NE(readTextFile(dir / "c.pcd").find("DATA binary\n"), std::string::npos);
}

TEST(WriteCloud, NonFinitePointsAreWrittenAndDroppedOnReading) {
  TempDir dir;
  Cloud cloud = sampleCloud();
  cloud[2].y = std::numeric_limits<float>::quiet_NaN();
  for (const char* name : {"c.ply", "c.pcd", "c.xyz"}) {
    const auto path = (dir / name).string();
    io::writeCloud(path, cloud, false);
    const io::Scan scan = io::readScan(path);
    EXPECT_EQ(scan.dropped_nonfinite, 1u) << name;
    EXPECT_EQ(scan.cloud->size(), cloud.size() - 1) << name;
  }
}

void expectSameMesh(const geometry::TriangleMesh& expected, const io::Scan& scan, bool normals, float tol) {
  ASSERT_TRUE(scan.mesh);
  EXPECT_EQ(scan.mesh->triangles, expected.triangles);
  expectSamePoints(expected.vertices, scan, tol);
  ASSERT_EQ(scan.mesh->vertices.size(), expected.vertices.size());
  for (std::size_t i = 0; i < expected.vertices.size(); ++i)
    EXPECT_LE((scan.mesh->vertices[i] - expected.vertices[i]).norm(), tol) << i;
  ASSERT_EQ(scan.mesh->hasVertexNormals(), normals);
  EXPECT_EQ(scan.has_normals, normals);
  if (normals) {
    for (std::size_t i = 0; i < expected.vertices.size(); ++i)
      EXPECT_LE((scan.mesh->vertex_normals[i] - expected.vertex_normals[i]).norm(), 1e-6f) << i;
  }
}

TEST(WriteMesh, PlyRoundTripWithAndWithoutNormals) {
  TempDir dir;
  for (const bool normals : {false, true}) {
    const geometry::TriangleMesh mesh = sampleMesh(normals);
    const auto path = (dir / (normals ? "n.ply" : "p.ply")).string();
    io::writeMesh(path, mesh);
    expectSameMesh(mesh, io::readScan(path), normals, 0.0f);
  }
}

TEST(WriteMesh, PlyCarriesScalarsAndColours) {
  TempDir dir;
  const geometry::TriangleMesh mesh = sampleMesh(true);
  io::MeshExtras extras;
  io::VertexScalar s{"s", {}}, label{"segment", {}, /*integer=*/true};
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    s.values.push_back(0.25f * float(i));
    label.values.push_back(float(i % 3));
    extras.colors.push_back({static_cast<unsigned char>(i), 128, static_cast<unsigned char>(255 - i)});
  }
  extras.scalars = {s, label};
  const auto path = (dir / "x.ply").string();
  io::writeMesh(path, mesh, extras);
  const std::string bytes = readTextFile(path);
  const std::size_t end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  for (const char* line : {"format binary_little_endian 1.0", "element vertex 16", "property float nx",
                           "property uchar red", "property uchar blue", "property float s\n", "property int segment\n",
                           "element face 18", "property list uchar int vertex_indices"})
    EXPECT_NE(header.find(line), std::string::npos) << line;
  // Vertex 5's record: x y z nx ny nz r g b s segment.
  const std::size_t record = 4 * 6 + 3 + 4 * 2;
  const char* v5 = bytes.data() + end + 11 + 5 * record;
  float x, sv;
  std::int32_t seg;
  std::memcpy(&x, v5, 4);
  EXPECT_EQ(x, mesh.vertices[5].x());
  EXPECT_EQ(static_cast<unsigned char>(v5[24]), 5);
  EXPECT_EQ(static_cast<unsigned char>(v5[25]), 128);
  EXPECT_EQ(static_cast<unsigned char>(v5[26]), 250);
  std::memcpy(&sv, v5 + 27, 4);
  std::memcpy(&seg, v5 + 31, 4);
  EXPECT_FLOAT_EQ(sv, 1.25f);
  EXPECT_EQ(seg, 2);
  EXPECT_EQ(bytes.size(), end + 11 + 16 * record + 18 * 13);
  // PCL's reader takes it back, extras and all.
  expectSameMesh(mesh, io::readScan(path), true, 0.0f);
}

TEST(WriteMesh, ObjRoundTripWithAndWithoutNormals) {
  TempDir dir;
  for (const bool normals : {false, true}) {
    const geometry::TriangleMesh mesh = sampleMesh(normals);
    const auto path = (dir / (normals ? "n.obj" : "p.obj")).string();
    io::writeMesh(path, mesh);
    expectSameMesh(mesh, io::readScan(path), normals, 1e-5f);
  }
}

TEST(WriteMesh, StlRoundTripKeepsTheTriangles) {
  TempDir dir;
  const geometry::TriangleMesh mesh = sampleMesh(false);
  const auto path = (dir / "m.stl").string();
  io::writeMesh(path, mesh);
  EXPECT_EQ(std::filesystem::file_size(path), 84u + 50u * mesh.triangles.size()) << "binary STL";
  const io::Scan scan = io::readScan(path);
  ASSERT_TRUE(scan.mesh);
  EXPECT_EQ(scan.mesh->vertices.size(), mesh.vertices.size());
  EXPECT_EQ(triangleSoup(*scan.mesh), triangleSoup(mesh));
}

TEST(WriteErrors, UnwritablePathsNameThePath) {
  TempDir dir;
  const auto missing_dir = (dir / "no" / "such" / "dir").string();
  auto expectError = [](const std::function<void()>& f, const std::string& path, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << path << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const Cloud cloud = sampleCloud();
  const geometry::TriangleMesh mesh = sampleMesh(true);
  for (const char* name : {"/c.ply", "/c.pcd", "/c.xyz"}) {
    const std::string p = missing_dir + name;
    expectError([&] { io::writeCloud(p, cloud, true); }, p, "cannot open for writing");
  }
  for (const char* name : {"/m.ply", "/m.obj", "/m.stl"}) {
    const std::string p = missing_dir + name;
    expectError([&] { io::writeMesh(p, mesh); }, p, "cannot open for writing");
  }
  std::filesystem::create_directories(dir / "d.ply");
  const std::string d = (dir / "d.ply").string();
  expectError([&] { io::writeCloud(d, cloud, false); }, d, "directory");
  expectError([&] { io::writeMesh(d, mesh); }, d, "directory");
  const std::string las = (dir / "c.las").string();
  expectError([&] { io::writeCloud(las, cloud, false); }, las, "unknown");
  expectError([&] { io::writeMesh(las, mesh); }, las, "unknown");
  const std::string e = (dir / "e.ply").string();
  expectError([&] { io::writeCloud(e, Cloud(), false); }, e, "empty");
  expectError([&] { io::writeMesh(e, geometry::TriangleMesh()); }, e, "without vertices");
  io::MeshExtras extras;
  extras.scalars.push_back({"s", {1.0f}});
  expectError([&] { io::writeMesh(e, mesh, extras); }, e, "vertex scalar 's'");
  extras.scalars = {{"bad name", std::vector<float>(mesh.vertices.size(), 0.0f)}};
  expectError([&] { io::writeMesh(e, mesh, extras); }, e, "property name");
  extras.scalars.clear();
  extras.colors.resize(3);
  expectError([&] { io::writeMesh(e, mesh, extras); }, e, "colours");
  geometry::TriangleMesh broken = mesh;
  broken.triangles.push_back({0, 1, 99});
  expectError([&] { io::writeMesh(e, broken); }, e, "uses vertex 99");
}

}  // namespace
}  // namespace dingdent::test
