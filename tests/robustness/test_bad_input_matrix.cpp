// The bad-input matrix, through the dingdent binary: every malformed scan, chain or option
// gives exit 2, exactly one stderr line "dingdent: error: <file or option>: <problem>",
// no crash, and no output folder. Degenerate but well-formed scans (one point, collinear,
// identical points) are decided per case: docs/deployment.md, "Degenerate scans".
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <fstream>

#include "../cli/cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {

class BadInputMatrix : public ::testing::Test {
protected:
  void SetUp() override { writeTextFile(dir / "panel.xyz", planeXyz(false)); }

  CommandResult run(const fs::path& input, const std::string& args = "") {
    return runDingdent("run " + quote(input) + " --output " + quote(dir / "out") + " " + args);
  }

  // Exit 2, one line naming `names` and containing `problem`, nothing left behind.
  // `before_work`: found before any stage ran, so the error is the only line; otherwise the
  // stages' progress lines come first and the error is the last line.
  void expectRejected(const fs::path& input, const std::string& args, const std::string& names,
                      const std::string& problem = "", bool before_work = true) {
    SCOPED_TRACE(input.filename().string() + " " + args);
    const auto r = run(input, args);
    EXPECT_EQ(r.signal, 0) << "crashed: " << r.err;
    EXPECT_EQ(r.exit_code, 2) << r.err;
    const auto last_start = r.err.rfind('\n', r.err.size() >= 2 ? r.err.size() - 2 : 0);
    const std::string last = last_start == std::string::npos ? r.err : r.err.substr(last_start + 1);
    if (before_work) {
      EXPECT_EQ(lineCount(r.err), 1) << r.err;
    }
    EXPECT_EQ(last.rfind("dingdent: error: ", 0), 0u) << r.err;
    EXPECT_EQ(lineCount(last), 1) << r.err;
    EXPECT_NE(r.err.find(names), std::string::npos) << "should name '" << names << "': " << r.err;
    EXPECT_NE(last.find(names), std::string::npos) << "the error line should name '" << names << "': " << r.err;
    if (!problem.empty()) {
      EXPECT_NE(last.find(problem), std::string::npos) << "should say '" << problem << "': " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "out")) << "nothing half-written";
    for (const auto& e : fs::directory_iterator(dir.path()))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }

  std::string linePoints(int n, bool identical) {
    std::ostringstream os;
    for (int i = 0; i < n; ++i) os << (identical ? 3.0 : i * 0.5) << " " << (identical ? 4.0 : i * 0.25) << " 1\n";
    return os.str();
  }

  TempDir dir;
};

}  // namespace

TEST_F(BadInputMatrix, EmptyAndZeroPointFiles) {
  writeTextFile(dir / "empty.xyz", "");
  expectRejected(dir / "empty.xyz", "", "empty.xyz", "empty");
  writeTextFile(dir / "empty.ply", "");
  expectRejected(dir / "empty.ply", "", "empty.ply", "empty");
  writeTextFile(dir / "zero.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n");
  expectRejected(dir / "zero.ply", "", "zero.ply");
  writeTextFile(dir / "zero.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\n"
                                  "HEIGHT 1\nPOINTS 0\nDATA ascii\n");
  expectRejected(dir / "zero.pcd", "", "zero.pcd");
  writeTextFile(dir / "comments.xyz", "# nothing but a comment\n\n");
  expectRejected(dir / "comments.xyz", "", "comments.xyz");
}

TEST_F(BadInputMatrix, NonFiniteAndHugeCoordinates) {
  writeTextFile(dir / "nan.xyz", "nan nan nan\nnan 1 2\n");
  expectRejected(dir / "nan.xyz", "", "nan.xyz");
  writeTextFile(dir / "inf.xyz", "inf 1 2\n1 -inf 2\n1 2 inf\n");
  expectRejected(dir / "inf.xyz", "", "inf.xyz");
  writeTextFile(dir / "huge.xyz", "1e30 0 0\n0 1e30 0\n0 0 1e30\n1 1 1\n");
  expectRejected(dir / "huge.xyz", "", "huge.xyz", "out of range");
  writeTextFile(dir / "huge.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n1e30 0 0\n0 1 0\n0 0 1\n");
  expectRejected(dir / "huge.ply", "", "huge.ply", "out of range");
}

TEST_F(BadInputMatrix, AFewNonFinitePointsAreDroppedAndTheRunCompletes) {
  writeTextFile(dir / "some_nan.xyz", planeXyz(false) + "nan 1 2\n1 inf 2\n");
  const auto r = run(dir / "some_nan.xyz");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("dropped 2 non-finite points"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "report.json"));
}

TEST_F(BadInputMatrix, PlyHeadersThatLieAndFacesOutOfRange) {
  writeTextFile(dir / "lies.ply", "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  expectRejected(dir / "lies.ply", "", "lies.ply");
  {
    // Binary: the header promises 1e6 vertices, the file holds 3.
    std::ofstream f(dir / "lies_binary.ply", std::ios::binary);
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 1000000\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n";
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    f.write(reinterpret_cast<const char*>(v), sizeof v);
  }
  expectRejected(dir / "lies_binary.ply", "", "lies_binary.ply");
  writeTextFile(dir / "faces.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                   "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  expectRejected(dir / "faces.ply", "", "faces.ply");
  writeTextFile(dir / "faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expectRejected(dir / "faces.obj", "", "faces.obj");
  writeTextFile(dir / "negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9\n");
  expectRejected(dir / "negative.obj", "", "negative.obj");
}

TEST_F(BadInputMatrix, BinaryBytesUnderATextExtension) {
  std::string bytes;
  for (int i = 0; i < 4096; ++i) bytes.push_back(static_cast<char>((i * 7919 + 13) & 0xff));
  for (const std::string name : {"binary.xyz", "binary.txt", "binary.obj", "binary.pcd", "binary.ply", "binary.stl"}) {
    writeTextFile(dir / name, bytes);
    expectRejected(dir / name, "", name);
  }
}

TEST_F(BadInputMatrix, DirectoriesAndUnreadableFiles) {
  fs::create_directory(dir / "folder.xyz");
  expectRejected(dir / "folder.xyz", "", "folder.xyz");
  expectRejected(dir / "missing.xyz", "", "missing.xyz");
  writeTextFile(dir / "locked.xyz", planeXyz(false));
  fs::permissions(dir / "locked.xyz", fs::perms::none);
  if (::geteuid() == 0) {
    fs::permissions(dir / "locked.xyz", fs::perms::owner_all);
    GTEST_SKIP() << "skipped the unreadable-file case: running as root, every file is readable";
  }
  expectRejected(dir / "locked.xyz", "", "locked.xyz");
  fs::permissions(dir / "locked.xyz", fs::perms::owner_all);
}

TEST_F(BadInputMatrix, BadChains) {
  const fs::path in = dir / "panel.xyz";
  writeTextFile(dir / "syntax.yaml", "pipeline:\n  - type: filters.voxel_grid\n    leaf: [1,\n");
  expectRejected(in, "--config " + quote(dir / "syntax.yaml"), "syntax.yaml:");
  writeTextFile(dir / "tabs.yaml", "pipeline:\n\t- type: filters.voxel_grid\n");
  expectRejected(in, "--config " + quote(dir / "tabs.yaml"), "tabs.yaml");
  writeTextFile(dir / "unknown.yaml", "pipeline:\n  - type: filters.no_such_stage\n");
  expectRejected(in, "--config " + quote(dir / "unknown.yaml"), "unknown.yaml:2:", "filters.no_such_stage");
  writeTextFile(dir / "type.yaml", "pipeline:\n  - type: filters.voxel_grid\n    leaf: [1, 2]\n");
  expectRejected(in, "--config " + quote(dir / "type.yaml"), "type.yaml:3:", "leaf");
  writeTextFile(dir / "range.yaml", "pipeline:\n  - type: filters.statistical_outlier\n    mean_k: 0\n");
  expectRejected(in, "--config " + quote(dir / "range.yaml"), "range.yaml:3:", "out of range");
  writeTextFile(dir / "empty.yaml", "");
  expectRejected(in, "--config " + quote(dir / "empty.yaml"), "empty.yaml");
  writeTextFile(dir / "binary.yaml", std::string("\x00\x01\x02\xff\xfe", 5));
  expectRejected(in, "--config " + quote(dir / "binary.yaml"), "binary.yaml");
  expectRejected(in, "--set filters.statistical_outlier.mean_k=abc", "mean_k");
  expectRejected(in, "--set filters.statistical_outlier.mean_k=-4", "mean_k", "out of range");
}

TEST_F(BadInputMatrix, BadOptions) {
  const fs::path in = dir / "panel.xyz";
  expectRejected(in, "--min-size 60 --max-size 10", "--min-size", "larger than --max-size");
  expectRejected(in, "--min-size nan", "--min-size");
  expectRejected(in, "--max-size inf", "--max-size");
  expectRejected(in, "--max-memory lots", "--max-memory");
}

TEST_F(BadInputMatrix, AScanAboveMaxMemoryIsRefusedUpFrontWithTheEstimate) {
  expectRejected(dir / "panel.xyz", "--max-memory 10M", "panel.xyz", "more than --max-memory");
  const auto r = run(dir / "panel.xyz", "--max-memory 10M");
  EXPECT_NE(r.err.find("6400 points need about"), std::string::npos) << r.err;
  EXPECT_EQ(run(dir / "panel.xyz", "--max-memory 0").exit_code, 0) << "0: no limit";
}

// Degenerate but well-formed: no surface to analyse. Decided as exit 2 (docs/deployment.md,
// "Degenerate scans"): reporting zero deformations would pass a panel nobody has looked at.
TEST_F(BadInputMatrix, ScansWithNoSurfaceAreRejected) {
  writeTextFile(dir / "one.xyz", "1 2 3\n");
  expectRejected(dir / "one.xyz", "", "one.xyz", "", false);
  writeTextFile(dir / "collinear.xyz", linePoints(300, false));
  expectRejected(dir / "collinear.xyz", "", "collinear.xyz", "", false);
  writeTextFile(dir / "identical.xyz", linePoints(300, true));
  expectRejected(dir / "identical.xyz", "", "identical.xyz", "", false);
  writeTextFile(dir / "two.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                 "property float z\nend_header\n0 0 0\n1 1 1\n");
  expectRejected(dir / "two.ply", "", "two.ply", "", false);
}

// A mesh that is a single triangle (or flat strip) is a surface, just too small to hold any
// deformation of the size asked for: exit 0, zero deformations.
TEST_F(BadInputMatrix, ATinyMeshIsAnalysedAndHasNoDeformation) {
  writeTextFile(dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const auto r = run(dir / "tri.obj");
  EXPECT_EQ(r.signal, 0) << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("0 deformations"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "out" / "report.json"));
}

// Found by fuzzing the chain loader: a --set list item that is not YAML escaped as a yaml-cpp
// exception ("internal error") instead of a bad-value error naming the parameter.
TEST_F(BadInputMatrix, ASetListItemThatIsNotYamlIsABadValue) {
  writeTextFile(dir / "crop.yaml", "- type: filters.crop_box\n  min: [0, 0, -10]\n  max: [100, 100, 10]\n");
  expectRejected(dir / "panel.xyz", "--config " + quote(dir / "crop.yaml") + " --set 'filters.crop_box.min=0,]0,0'", "min",
                 "is not a number");
}
