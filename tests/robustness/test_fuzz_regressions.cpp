// Every input a fuzzer found (tests/fuzz/regressions/<format>/) is read again here: each must
// be rejected with a dingdent::InputError naming the file, never crash. <format> is pcd, ply,
// obj, stl or xyz (read with readScan under that extension) or chain (loadChainText and the
// "#set" overrides written in it, as tests/fuzz/fuzz_chain.cpp does).
// A test that found no input would pass having checked nothing, so each one asserts that the
// folders it reads exist and hold files: those of kScanFormatsWithRegressions and chain/
// (the formats fuzzing has found inputs for; add a format there when its first one is
// committed). The other formats' folders are read too when they exist, and must not be empty.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/pipeline/chain.h"
#include "test_support.h"

using namespace dingdent;
namespace fs = std::filesystem;

namespace {

const char* const kScanFormatsWithRegressions[] = {"pcd", "stl"};

fs::path regressionsDir() { return test::sourceDir() / "tests" / "fuzz" / "regressions"; }

// The regression inputs of one format, sorted; none when its folder is absent.
std::vector<fs::path> filesOf(const std::string& format) {
  std::vector<fs::path> files;
  const fs::path dir = regressionsDir() / format;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Fails (naming the folder) unless regressions/<format>/ exists and holds at least one file;
// with `required` false an absent folder is fine, an empty one is not (git keeps no empty folder,
// so an empty one was emptied).
::testing::AssertionResult holdsInputs(const std::string& format, bool required) {
  const fs::path dir = regressionsDir() / format;
  if (!fs::exists(dir) && !required) return ::testing::AssertionSuccess();
  if (!fs::is_directory(dir)) return ::testing::AssertionFailure() << dir << " is not a folder: no regression input to read";
  if (filesOf(format).empty()) return ::testing::AssertionFailure() << dir << " holds no file: no regression input to read";
  return ::testing::AssertionSuccess();
}

bool isRequired(const std::string& format) {
  for (const char* f : kScanFormatsWithRegressions)
    if (format == f) return true;
  return false;
}

std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(FuzzRegressions, EveryFoundScanIsAnInputError) {
  test::TempDir dir;
  int n = 0;
  for (const std::string format : {"pcd", "ply", "obj", "stl", "xyz"}) {
    ASSERT_TRUE(holdsInputs(format, isRequired(format)));
    for (const auto& file : filesOf(format)) {
      // Under the extension the fuzzer used, whatever the regression file is called.
      const fs::path copy = dir / (file.filename().string() + "." + format);
      fs::copy_file(file, copy);
      try {
        io::readScan(copy.string());
        ADD_FAILURE() << file << " was accepted; a regression input must be rejected";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(copy.filename().string()), std::string::npos) << e.what();
      }
      ++n;
    }
  }
  ASSERT_GT(n, 0) << "no scan regression input read under " << regressionsDir();
  std::cout << n << " scan regression inputs read\n";
}

TEST(FuzzRegressions, EveryFoundChainIsAnInputError) {
  int n = 0;
  // As the fuzz target does it: load, then the "#set stage.key=value" comment lines as --set
  // overrides. Each regression must give an InputError somewhere, and nothing else may escape.
  ASSERT_TRUE(holdsInputs("chain", true));
  for (const auto& file : filesOf("chain")) {
    const std::string text = bytesOf(file);
    bool rejected = false;
    try {
      pipeline::Chain chain = pipeline::loadChainText(text, file.filename().string());
      std::size_t at = 0;
      while ((at = text.find("#set ", at)) != std::string::npos) {
        at += 5;
        try {
          pipeline::applyOverride(chain, text.substr(at, text.find('\n', at) - at));
        } catch (const InputError&) {
          rejected = true;
        }
      }
    } catch (const InputError&) {
      rejected = true;
    }
    EXPECT_TRUE(rejected) << file;
    ++n;
  }
  ASSERT_GT(n, 0) << "no chain regression input read under " << regressionsDir();
  std::cout << n << " chain regression inputs read\n";
}
