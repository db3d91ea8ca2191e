#pragma once
// Runs the dingdent binary on small scans written by the test.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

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

// One line of a CSV without quoted cells (evaluate-suite's suite.csv), a trailing empty cell kept.
inline std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// evaluate-suite's suite.csv by scan name ("total" too), each row by column name.
using SuiteRow = std::map<std::string, std::string>;
inline std::map<std::string, SuiteRow> readSuiteCsv(const std::filesystem::path& csv_path) {
  std::ifstream csv(csv_path);
  std::string line;
  std::map<std::string, SuiteRow> rows;
  if (!std::getline(csv, line)) return rows;
  const auto header = splitCsv(line);
  while (std::getline(csv, line)) {
    const auto cells = splitCsv(line);
    SuiteRow row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows[row["scan"]] = row;
  }
  return rows;
}

}  // namespace dingdent::test
