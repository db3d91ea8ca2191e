#pragma once
// Helpers for the io tests: hand-made files of every format (so the tests control every
// byte), and assertions on InputError.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "dingdent/common/error.h"
#include "dingdent/io/scan_reader.h"
#include "test_support.h"

namespace dingdent::test {

// Appends the raw bytes of a value (little-endian host assumed by the tests, checked once).
template <typename T>
void putBytes(std::string& out, T v, bool big_endian = false) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

struct TestPoints {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  // empty or one per point
  std::vector<std::vector<int>> faces;   // any number of corners
};

// A small, irregular set: 5 points, normals of unit length, two triangles and a quad.
TestPoints samplePoints();

std::string pcdAscii(const TestPoints& t, const std::string& extra_header = "");
std::string pcdBinary(const TestPoints& t, const std::string& extra_header = "");
std::string plyAscii(const TestPoints& t);
std::string plyBinary(const TestPoints& t, bool big_endian = false);
std::string objText(const TestPoints& t);
std::string stlAscii(const TestPoints& t);   // triangles only
std::string stlBinary(const TestPoints& t);  // triangles only
std::string xyzText(const TestPoints& t);

std::string randomBytes(std::size_t n, unsigned seed);

// Writes the bytes and returns the path as a string.
std::string writeFile(const TempDir& dir, const std::string& name, const std::string& bytes);

// Runs readScan and expects an InputError whose what() contains the path (and `needle`,
// when given). Returns the message.
std::string expectInputError(const std::string& path, const std::string& needle = "",
                             const io::ScanReadOptions& options = {});

// Every point of `expected` is at the same index in the scan's cloud, within tol.
void expectSamePoints(const std::vector<Eigen::Vector3f>& expected, const io::Scan& scan, float tol = 0.0f);

// The scan's triangles as sorted sets of corner coordinates, for comparing meshes whose
// vertex order may differ (STL).
std::vector<std::array<float, 9>> triangleSoup(const geometry::TriangleMesh& mesh);

}  // namespace dingdent::test
