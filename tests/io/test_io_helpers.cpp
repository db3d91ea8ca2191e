#include "test_io_helpers.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <random>
#include <sstream>

namespace dingdent::test {
namespace {

std::string num(float v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::vector<std::array<int, 3>> fanTriangles(const TestPoints& t) {
  std::vector<std::array<int, 3>> tris;
  for (const auto& f : t.faces)
    for (std::size_t k = 2; k < f.size(); ++k) tris.push_back({f[0], f[k - 1], f[k]});
  return tris;
}

}  // namespace

TestPoints samplePoints() {
  TestPoints t;
  t.points = {{0.f, 0.f, 0.f}, {1.5f, 0.f, 0.25f}, {0.f, 2.f, -0.5f}, {1.25f, 2.5f, 0.125f}, {-3.f, 1.f, 4.75f}};
  t.normals = {{0.f, 0.f, 1.f}, {0.f, 1.f, 0.f}, {1.f, 0.f, 0.f}, {0.6f, 0.8f, 0.f}, {0.f, -0.6f, 0.8f}};
  t.faces = {{0, 1, 2}, {1, 3, 2}, {0, 2, 4, 1}};
  return t;
}

std::string pcdAscii(const TestPoints& t, const std::string& extra_header) {
  const bool n = !t.normals.empty();
  std::ostringstream s;
  s << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
  s << (n ? "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\nCOUNT 1 1 1 1 1 1\n"
          : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n");
  s << "WIDTH " << t.points.size() << "\nHEIGHT 1\n" << extra_header << "POINTS " << t.points.size() << "\nDATA ascii\n";
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    s << num(t.points[i].x()) << " " << num(t.points[i].y()) << " " << num(t.points[i].z());
    if (n) s << " " << num(t.normals[i].x()) << " " << num(t.normals[i].y()) << " " << num(t.normals[i].z());
    s << "\n";
  }
  return s.str();
}

std::string pcdBinary(const TestPoints& t, const std::string& extra_header) {
  const bool n = !t.normals.empty();
  std::ostringstream s;
  s << "VERSION 0.7\n";
  s << (n ? "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\nCOUNT 1 1 1 1 1 1\n"
          : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n");
  s << "WIDTH " << t.points.size() << "\nHEIGHT 1\n" << extra_header << "POINTS " << t.points.size() << "\nDATA binary\n";
  std::string out = s.str();
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) putBytes<float>(out, t.points[i][k]);
    if (n)
      for (int k = 0; k < 3; ++k) putBytes<float>(out, t.normals[i][k]);
  }
  return out;
}

std::string plyAscii(const TestPoints& t) {
  const bool n = !t.normals.empty();
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\ncomment test\nelement vertex " << t.points.size() << "\n";
  s << "property float x\nproperty float y\nproperty float z\n";
  if (n) s << "property float nx\nproperty float ny\nproperty float nz\n";
  if (!t.faces.empty()) s << "element face " << t.faces.size() << "\nproperty list uchar int vertex_indices\n";
  s << "end_header\n";
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    s << num(t.points[i].x()) << " " << num(t.points[i].y()) << " " << num(t.points[i].z());
    if (n) s << " " << num(t.normals[i].x()) << " " << num(t.normals[i].y()) << " " << num(t.normals[i].z());
    s << "\n";
  }
  for (const auto& f : t.faces) {
    s << f.size();
    for (int v : f) s << " " << v;
    s << "\n";
  }
  return s.str();
}

std::string plyBinary(const TestPoints& t, bool big_endian) {
  const bool n = !t.normals.empty();
  std::ostringstream s;
  s << "ply\nformat " << (big_endian ? "binary_big_endian" : "binary_little_endian") << " 1.0\nelement vertex "
    << t.points.size() << "\n";
  s << "property float x\nproperty float y\nproperty float z\n";
  if (n) s << "property float nx\nproperty float ny\nproperty float nz\n";
  if (!t.faces.empty()) s << "element face " << t.faces.size() << "\nproperty list uchar int vertex_indices\n";
  s << "end_header\n";
  std::string out = s.str();
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) putBytes<float>(out, t.points[i][k], big_endian);
    if (n)
      for (int k = 0; k < 3; ++k) putBytes<float>(out, t.normals[i][k], big_endian);
  }
  for (const auto& f : t.faces) {
    putBytes<std::uint8_t>(out, static_cast<std::uint8_t>(f.size()));
    for (int v : f) putBytes<std::int32_t>(out, v, big_endian);
  }
  return out;
}

std::string objText(const TestPoints& t) {
  std::ostringstream s;
  s << "# test object\no sample\n";
  for (const auto& p : t.points) s << "v " << num(p.x()) << " " << num(p.y()) << " " << num(p.z()) << "\n";
  for (const auto& nn : t.normals) s << "vn " << num(nn.x()) << " " << num(nn.y()) << " " << num(nn.z()) << "\n";
  for (const auto& f : t.faces) {
    s << "f";
    for (int v : f) {
      s << " " << v + 1;
      if (!t.normals.empty()) s << "//" << v + 1;
    }
    s << "\n";
  }
  return s.str();
}

std::string stlAscii(const TestPoints& t) {
  std::ostringstream s;
  s << "solid sample\n";
  for (const auto& tri : fanTriangles(t)) {
    s << " facet normal 0 0 1\n  outer loop\n";
    for (int v : tri) s << "   vertex " << num(t.points[v].x()) << " " << num(t.points[v].y()) << " " << num(t.points[v].z()) << "\n";
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid sample\n";
  return s.str();
}

std::string stlBinary(const TestPoints& t) {
  const auto tris = fanTriangles(t);
  std::string out(80, ' ');
  out.replace(0, 11, "binary test");
  putBytes<std::uint32_t>(out, static_cast<std::uint32_t>(tris.size()));
  for (const auto& tri : tris) {
    for (int k = 0; k < 3; ++k) putBytes<float>(out, k == 2 ? 1.f : 0.f);
    for (int v : tri)
      for (int k = 0; k < 3; ++k) putBytes<float>(out, t.points[v][k]);
    putBytes<std::uint16_t>(out, 0);
  }
  return out;
}

std::string xyzText(const TestPoints& t) {
  std::ostringstream s;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    s << num(t.points[i].x()) << " " << num(t.points[i].y()) << " " << num(t.points[i].z());
    if (!t.normals.empty()) s << " " << num(t.normals[i].x()) << " " << num(t.normals[i].y()) << " " << num(t.normals[i].z());
    s << "\n";
  }
  return s.str();
}

std::string randomBytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string out(n, '\0');
  for (auto& c : out) c = static_cast<char>(rng() & 0xff);
  return out;
}

std::string writeFile(const TempDir& dir, const std::string& name, const std::string& bytes) {
  const auto path = dir / name;
  writeTextFile(path, bytes);
  return path.string();
}

std::string expectInputError(const std::string& path, const std::string& needle, const io::ScanReadOptions& options) {
  try {
    io::readScan(path, options);
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << "message does not name the path: " << what;
    if (!needle.empty()) {
      EXPECT_NE(what.find(needle), std::string::npos) << "expected '" << needle << "' in: " << what;
    }
    return what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": expected dingdent::InputError, got another exception: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << path << ": expected dingdent::InputError, but the file was read";
  return {};
}

void expectSamePoints(const std::vector<Eigen::Vector3f>& expected, const io::Scan& scan, float tol) {
  ASSERT_TRUE(scan.cloud);
  ASSERT_EQ(scan.cloud->size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& p = (*scan.cloud)[i];
    EXPECT_NEAR(p.x, expected[i].x(), tol) << "point " << i;
    EXPECT_NEAR(p.y, expected[i].y(), tol) << "point " << i;
    EXPECT_NEAR(p.z, expected[i].z(), tol) << "point " << i;
  }
}

std::vector<std::array<float, 9>> triangleSoup(const geometry::TriangleMesh& mesh) {
  std::vector<std::array<float, 9>> soup;
  for (const auto& t : mesh.triangles) {
    // Rotate so the lexicographically smallest corner comes first (keeps the winding).
    std::array<std::array<float, 3>, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = {mesh.vertices[t[k]].x(), mesh.vertices[t[k]].y(), mesh.vertices[t[k]].z()};
    const int first = static_cast<int>(std::min_element(c.begin(), c.end()) - c.begin());
    std::array<float, 9> e;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) e[3 * k + d] = c[(first + k) % 3][d];
    soup.push_back(e);
  }
  std::sort(soup.begin(), soup.end());
  return soup;
}

}  // namespace dingdent::test
