// Every bad input: exit 2, one line on stderr that begins "dingdent: error:" and names the
// file (or option) and the problem, and no output folder.
#include <gtest/gtest.h>

#include "cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {
class BadInput : public ::testing::Test {
protected:
  void SetUp() override { writeTextFile(dir / "panel.xyz", planeXyz(false)); }
  // Runs `run <input> --output <dir>/out <args>` and checks the contract.
  // `before_work`: the problem is found before any stage runs, so the error is the only
  // line; otherwise the stages' progress lines come first and the error is the last line.
  void expectRejected(const std::string& input, const std::string& args, const std::string& names, bool before_work = true) {
    const auto r = runDingdent("run " + quote(input) + " --output " + quote(dir / "out") + " " + args);
    EXPECT_EQ(r.exit_code, 2) << input << " " << args << "\n" << r.err;
    EXPECT_EQ(r.signal, 0);
    const auto last_line = r.err.rfind('\n', r.err.size() >= 2 ? r.err.size() - 2 : 0);
    const std::string last = last_line == std::string::npos ? r.err : r.err.substr(last_line + 1);
    EXPECT_EQ(last.rfind("dingdent: error: ", 0), 0u) << r.err;
    if (before_work) {
      EXPECT_EQ(lineCount(r.err), 1) << r.err;
    }
    EXPECT_NE(r.err.find(names), std::string::npos) << "should name '" << names << "': " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "nothing half-written";
    for (const auto& e : fs::directory_iterator(dir.path()))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  TempDir dir;
};
}  // namespace

TEST_F(BadInput, MissingEmptyGarbageAndDirectoryInputs) {
  expectRejected((dir / "absent.ply").string(), "", "absent.ply");
  writeTextFile(dir / "empty.pcd", "");
  expectRejected((dir / "empty.pcd").string(), "", "empty.pcd");
  writeTextFile(dir / "garbage.ply", std::string(500, '\x7f') + "ply?");
  expectRejected((dir / "garbage.ply").string(), "", "garbage.ply");
  writeTextFile(dir / "words.xyz", "one two three\n");
  expectRejected((dir / "words.xyz").string(), "", "words.xyz");
  writeTextFile(dir / "nan.xyz", "nan nan nan\ninf 1 2\n");
  expectRejected((dir / "nan.xyz").string(), "", "nan.xyz");
  fs::create_directory(dir / "folder.ply");
  expectRejected((dir / "folder.ply").string(), "", "folder.ply");
  writeTextFile(dir / "scan.las", "x");
  expectRejected((dir / "scan.las").string(), "", "scan.las");
}

TEST_F(BadInput, BadChainFiles) {
  const std::string in = (dir / "panel.xyz").string();
  writeTextFile(dir / "syntax.yaml", "pipeline:\n  - type: filters.voxel_grid\n    leaf: [1,\n");
  expectRejected(in, "--config " + quote(dir / "syntax.yaml"), "syntax.yaml:");
  writeTextFile(dir / "unknown.yaml", "pipeline:\n  - type: filters.voxelgrid\n");
  expectRejected(in, "--config " + quote(dir / "unknown.yaml"), "unknown.yaml:2:11");
  writeTextFile(dir / "type.yaml", "pipeline:\n  - type: filters.voxel_grid\n    leaf: big\n");
  expectRejected(in, "--config " + quote(dir / "type.yaml"), "type.yaml:3:11");
  writeTextFile(dir / "range.yaml", "pipeline:\n  - type: filters.statistical_outlier\n    mean_k: -3\n");
  expectRejected(in, "--config " + quote(dir / "range.yaml"), "out of range");
  expectRejected(in, "--config " + quote(dir / "none.yaml"), "none.yaml");
}

TEST_F(BadInput, BadOptions) {
  const std::string in = (dir / "panel.xyz").string();
  expectRejected(in, "--min-size 60 --max-size 10", "--min-size");
  expectRejected(in, "--min-size -1", "--min-size");
  expectRejected(in, "--set filters.mls.radius=1", "no stage 'filters.mls'");
  expectRejected(in, "--set filters.normals.nope=1", "nope");
  expectRejected(in, "--viewpoint 1,2", "--viewpoint");
  expectRejected(in, "--viewpoint a,b,c", "--viewpoint");
  expectRejected(in, "--units km", "--units");
  expectRejected(in, "--no-such-option", "no-such-option");
}

TEST_F(BadInput, ACropThatRemovesEverythingIsAnErrorAndLeavesNothing) {
  writeTextFile(dir / "crop.yaml", "- type: filters.crop_box\n  min: [100, 100, 100]\n  max: [200, 200, 200]\n");
  expectRejected((dir / "panel.xyz").string(), "--config " + quote(dir / "crop.yaml"), "no points left", false);
}

TEST_F(BadInput, ValidateReportsTheSameErrors) {
  writeTextFile(dir / "unknown.yaml", "pipeline:\n  - type: filters.voxelgrid\n");
  const auto r = runDingdent("validate " + quote(dir / "unknown.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lineCount(r.err), 1);
  EXPECT_NE(r.err.find("unknown.yaml:2:11: unknown stage type"), std::string::npos) << r.err;
}
