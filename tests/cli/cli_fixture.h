#pragma once
// Runs the dingdent binary on small scans written by the test.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "test_support.h"

namespace dingdent::test {

// A noisy 40 x 40 mm plane at 0.5 mm spacing as .xyz text, optionally with normals
// (nz = normal_z) and a few far outliers.
inline std::string planeXyz(bool with_normals, float normal_z = 1.0f, int outliers = 0) {
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::uniform_real_distribution<float> jitter(-0.15f, 0.15f);  // a real scan is not a perfect grid
  std::ostringstream os;
  os << "# test plane\n";
  for (int j = 0; j < 80; ++j)
    for (int i = 0; i < 80; ++i) {
      os << i * 0.5f + jitter(rng) << " " << j * 0.5f + jitter(rng) << " " << noise(rng);
      if (with_normals) os << " 0 0 " << normal_z;
      os << "\n";
    }
  for (int k = 0; k < outliers; ++k) {
    os << 5 + k << " " << 7 + k << " " << 15 + k;
    if (with_normals) os << " 0 0 1";
    os << "\n";
  }
  return os.str();
}

inline std::string quote(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

inline CommandResult runDingdent(const std::string& args) {
  return runCommand(quote(dingdentBinary()) + " " + args);
}

// Counts the lines of stderr (the contract: bad input gives exactly one).
inline int lineCount(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n' ? 1 : 0;
  return n;
}

}  // namespace dingdent::test
