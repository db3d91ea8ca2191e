#pragma once
// A known run folder for the inspection tests (a flat grid panel with one dent and one ding,
// run through the real chain), a display for rendering, and PNG pixels.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <memory>
#include <string>

#include "dingdent/viz/run_folder.h"
#include "test_support.h"

namespace dingdent::test {

// The run folder, made once per test program in a temporary folder.
const std::filesystem::path& knownRunDir();
std::shared_ptr<viz::RunFolder> knownRun();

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
};
Png readPng(const std::filesystem::path& path);
Png decodePng(const std::string& bytes);

}  // namespace dingdent::test
