#pragma once
// For tests that render: a display (the one there is, or an Xvfb started once per test
// program) and the pixels of a PNG.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace dingdent::test {

// True when rendering can happen: DISPLAY usable, or an Xvfb we started. Otherwise the reason.
bool ensureDisplay(std::string* why);

#define DINGDENT_REQUIRE_DISPLAY()                                                          \
  do {                                                                                      \
    std::string why_;                                                                       \
    if (!::dingdent::test::ensureDisplay(&why_)) GTEST_SKIP() << "skipped: no display and " << why_; \
  } while (0)

struct Png {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // row 0 at the top
  std::array<int, 3> at(int col, int row) const;
  // Pixels within `tolerance` of the colour in every channel, in the window of columns
  // [col0, col1] and rows [row0, row1] (clipped to the image), or in the whole image.
  int countNear(const std::array<int, 3>& rgb, int tolerance, int col0, int row0, int col1, int row1) const;
  int countNear(const std::array<int, 3>& rgb, int tolerance) const;
};
Png readPng(const std::filesystem::path& path);
Png decodePng(const std::string& bytes);

}  // namespace dingdent::test
