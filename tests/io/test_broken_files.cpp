// Broken input of every kind: each must be a dingdent::InputError naming the file, never a
// crash, a hang or another exception.
#include <sys/stat.h>
#include <unistd.h>

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <vtkObject.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <random>

#include "dingdent/common/printable.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/io/scan_writer.h"
#include "test_io_helpers.h"

namespace dingdent::test {
namespace {

const char* const kExtensions[] = {".pcd", ".ply", ".obj", ".stl", ".xyz", ".txt"};

TEST(BrokenFiles, LibraryConsoleSettingsAreRestored) {
  TempDir dir;
  const auto before = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_DEBUG);
  vtkObject::GlobalWarningDisplayOn();
  expectInputError(writeFile(dir, "g.stl", randomBytes(1000, 9)));
  expectInputError(writeFile(dir, "t.ply", plyBinary(samplePoints()).substr(0, 200)));
  io::readScan(writeFile(dir, "ok.obj", objText(samplePoints())));
  EXPECT_EQ(pcl::console::getVerbosityLevel(), pcl::console::L_DEBUG);
  EXPECT_EQ(vtkObject::GetGlobalWarningDisplay(), 1);
  pcl::console::setVerbosityLevel(before);
}

TEST(BrokenFiles, MissingFile) {
  TempDir dir;
  for (const char* ext : kExtensions) expectInputError((dir / (std::string("missing") + ext)).string(), "no such file");
}

TEST(BrokenFiles, Directory) {
  TempDir dir;
  std::filesystem::create_directories(dir / "scan.ply");
  expectInputError((dir / "scan.ply").string(), "is a directory");
}

TEST(BrokenFiles, EmptyFileOfEveryExtension) {
  TempDir dir;
  for (const char* ext : kExtensions) expectInputError(writeFile(dir, std::string("empty") + ext, ""), "empty");
}

TEST(BrokenFiles, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "skipped: running as root, where chmod 000 does not stop reading";
  TempDir dir;
  const auto path = writeFile(dir, "locked.xyz", "1 2 3\n");
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  expectInputError(path, "not readable");
}

TEST(BrokenFiles, UnknownExtensionNamesTheSupportedOnes) {
  TempDir dir;
  const std::string msg = expectInputError(writeFile(dir, "scan.las", "1 2 3\n"), "unknown scan format");
  EXPECT_NE(msg.find(io::supportedScanExtensions()), std::string::npos) << msg;
  expectInputError(writeFile(dir, "noextension", "1 2 3\n"), ".pcd, .ply");
}

TEST(BrokenFiles, ZeroPoints) {
  TempDir dir;
  TestPoints none;
  expectInputError(writeFile(dir, "a.pcd", pcdAscii(none)), "no finite points");
  expectInputError(writeFile(dir, "b.pcd", pcdBinary(none)), "no finite points");
  expectInputError(writeFile(dir, "a.ply", plyAscii(none)), "no finite points");
  expectInputError(writeFile(dir, "b.ply", plyBinary(none)), "no finite points");
  expectInputError(writeFile(dir, "c.xyz", "# only a comment\n\n"), "no finite points");
  expectInputError(writeFile(dir, "d.obj", "# nothing\n"), "no finite points");
  expectInputError(writeFile(dir, "e.stl", "solid x\nendsolid x\n"), "no finite points");
  std::string stl(80, ' ');
  putBytes<std::uint32_t>(stl, 0);
  expectInputError(writeFile(dir, "f.stl", stl), "no finite points");
}

TEST(BrokenFiles, TruncatedBinaryPcd) {
  TempDir dir;
  const std::string full = pcdBinary(samplePoints());
  for (std::size_t cut : {full.size() - 1, full.size() - 13, full.size() - 24 * 5 + 3})
    expectInputError(writeFile(dir, "t" + std::to_string(cut) + ".pcd", full.substr(0, cut)), "truncated");
  // The header itself cut short.
  expectInputError(writeFile(dir, "h.pcd", full.substr(0, 40)), "");
}

TEST(BrokenFiles, TruncatedCompressedPcd) {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int i = 0; i < 500; ++i) cloud.push_back(pcl::PointXYZ(float(i), float(i * i % 17), 0.5f * float(i)));
  const auto path = (dir / "c.pcd").string();
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path, cloud), 0);
  const std::string full = readTextFile(path);
  ASSERT_EQ(io::readScan(path).cloud->size(), 500u);
  expectInputError(writeFile(dir, "c1.pcd", full.substr(0, full.size() - 10)), "truncated");
  std::string lying = full;
  const std::size_t data = lying.find("DATA binary_compressed\n") + 23;
  lying[data + 4] = static_cast<char>(lying[data + 4] + 1);  // uncompressed size no longer matches
  expectInputError(writeFile(dir, "c2.pcd", lying), "");
}

TEST(BrokenFiles, TruncatedAsciiPcd) {
  TempDir dir;
  const std::string full = pcdAscii(samplePoints());
  expectInputError(writeFile(dir, "t.pcd", full.substr(0, full.rfind('\n', full.size() - 2) + 1)), "truncated");
}

TEST(BrokenFiles, PcdHeaderInconsistent) {
  TempDir dir;
  std::string text = pcdAscii(samplePoints());
  text.replace(text.find("POINTS 5"), 8, "POINTS 7");
  expectInputError(writeFile(dir, "a.pcd", text), "POINTS");
  std::string fields = pcdAscii(samplePoints());
  fields.replace(fields.find("SIZE 4 4 4 4 4 4"), 16, "SIZE 4 4 4 4 4");
  expectInputError(writeFile(dir, "b.pcd", fields), "");
  expectInputError(writeFile(dir, "c.pcd", "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"),
                   "x, y and z");
  expectInputError(writeFile(dir, "d.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 99999999999\nHEIGHT 99999999\nDATA binary\n"),
                   "");
}

TEST(BrokenFiles, TruncatedBinaryPly) {
  TempDir dir;
  const std::string full = plyBinary(samplePoints());
  for (std::size_t cut : {full.size() - 1, full.size() - 17, full.size() - 60})
    expectInputError(writeFile(dir, "t" + std::to_string(cut) + ".ply", full.substr(0, cut)), "truncated");
  const std::string points = plyBinary(TestPoints{samplePoints().points, {}, {}});
  expectInputError(writeFile(dir, "p.ply", points.substr(0, points.size() - 5)), "truncated");
  expectInputError(writeFile(dir, "h.ply", full.substr(0, 30)), "end_header");
}

TEST(BrokenFiles, PlyLyingAboutCounts) {
  TempDir dir;
  const TestPoints t = samplePoints();
  for (const bool binary : {false, true}) {
    const std::string good = binary ? plyBinary(t) : plyAscii(t);
    const std::string tag = binary ? "b" : "a";
    for (const char* lie : {"element vertex 6", "element vertex 4", "element vertex 4000000000"}) {
      std::string bad = good;
      bad.replace(bad.find("element vertex 5"), 16, lie);
      expectInputError(writeFile(dir, tag + std::string(lie).substr(15) + ".ply", bad), "");
    }
    for (const char* lie : {"element face 4", "element face 2", "element face 99999999"}) {
      std::string bad = good;
      bad.replace(bad.find("element face 3"), 14, lie);
      expectInputError(writeFile(dir, tag + "f" + std::string(lie).substr(13) + ".ply", bad), "");
    }
  }
}

TEST(BrokenFiles, FaceIndexOutOfRange) {
  TempDir dir;
  TestPoints t = samplePoints();
  t.faces[1] = {1, 5, 2};
  std::string msg = expectInputError(writeFile(dir, "a.ply", plyAscii(t)), "face 1");
  EXPECT_NE(msg.find("vertex 5"), std::string::npos) << msg;
  expectInputError(writeFile(dir, "b.ply", plyBinary(t)), "face 1");
  t.faces[1] = {1, -1, 2};
  expectInputError(writeFile(dir, "c.ply", plyBinary(t)), "face 1");
  t.faces[1] = {1, 6, 2};
  expectInputError(writeFile(dir, "d.obj", objText(t)), "vertex 7");
  expectInputError(writeFile(dir, "e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"), "face");
}

// VTK's OBJ reader segfaults on a normal or texture reference that does not exist, and
// silently drops faces when the corner forms are mixed; both are caught before it runs.
TEST(BrokenFiles, ObjReferencesVtkCannotHandle) {
  TempDir dir;
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expectInputError(writeFile(dir, "a.obj", v + "f 1//1 2//1 3//1\n"), "normal 1 but the file has 0");
  expectInputError(writeFile(dir, "b.obj", v + "vn 0 0 1\nf 1//1 2//2 3//1\n"), "normal 2");
  expectInputError(writeFile(dir, "c.obj", v + "f 1/1 2/1 3/1\n"), "texture coordinate 1");
  expectInputError(writeFile(dir, "d.obj", v + "vt 0 0\nf 1/1 2/1 3/5\n"), ":5");
  expectInputError(writeFile(dir, "e.obj", v + "vn 0 0 1\nf 1//1 2 3//1\n"), "mix");
  expectInputError(writeFile(dir, "f.obj", v + "vn 0 0 1\nf 1//1 2//1 3//1\nf 1 2 3\n"), "mix");
  expectInputError(writeFile(dir, "g.obj", v + "vn 0 0 1\nf 1//1 2//2//2 3//1\n"), "not a vertex reference");
  expectInputError(writeFile(dir, "h.obj", v + "f 1 2\n"), "at least 3");
  // Fewer normals than vertices, not paired by the faces: PCL's conversion of VTK's result
  // would read past the end of the normals (found by AddressSanitizer).
  expectInputError(writeFile(dir, "i.obj", v + "vn 0 0 1\nvn 0 0 1\n"), "2 normals ('vn') for 3 vertices");
  expectInputError(writeFile(dir, "j.obj", v + "v 1 1 0\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 -3//-1\n"), "normals ('vn')");
  // Paired by the faces it is fine: VTK splits vertices per (vertex, normal) pair.
  const io::Scan paired = io::readScan(writeFile(dir, "k.obj", v + "vn 0 0 1\nvn 0 0 -1\nf 1//1 2//1 3//2\n"));
  ASSERT_TRUE(paired.mesh);
  EXPECT_EQ(paired.mesh->triangles.size(), 1u);
  // Well-formed references of every kind are read.
  const io::Scan ok = io::readScan(writeFile(dir, "ok.obj", v + "vt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 -1/-1/-1\n"));
  ASSERT_TRUE(ok.mesh);
  EXPECT_EQ(ok.mesh->triangles.size(), 1u);
  EXPECT_TRUE(ok.has_normals);
}

TEST(BrokenFiles, AsciiStlWithBadVertexLines) {
  TempDir dir;
  std::string text = stlAscii(samplePoints());
  std::string bad = text;
  bad.replace(bad.find("vertex 1.5"), 10, "vertex abc");
  expectInputError(writeFile(dir, "a.stl", bad), "'abc' is not a number");
  bad = text;
  bad.replace(bad.find("vertex 1.5 0 0.25"), 17, "vertex 1.5 0");
  expectInputError(writeFile(dir, "b.stl", bad), "3 numbers");
  bad = text;
  bad.erase(bad.find("   vertex"), bad.find('\n', bad.find("   vertex")) + 1 - bad.find("   vertex"));
  expectInputError(writeFile(dir, "c.stl", bad), "multiple of 3");
}

TEST(BrokenFiles, MalformedPlyHeader) {
  TempDir dir;
  expectInputError(writeFile(dir, "a.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n"),
                   "z");
  expectInputError(writeFile(dir, "b.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n1\n"), "");
  expectInputError(writeFile(dir, "c.ply", "ply\nformat ascii 2.0 extra\nend_header\n"), "");
  std::string bad_token = plyAscii(samplePoints());
  bad_token.replace(bad_token.find("end_header\n") + 11, 1, "x");
  expectInputError(writeFile(dir, "d.ply", bad_token), "not a valid");
}

// Random bytes in a .pcd make PCL's own reader segfault (in its header parsing): our header
// check runs first. Random bytes in a .stl are read by VTK as a binary STL of random
// triangles: our size check rejects them.
TEST(BrokenFiles, GarbageBytesInEveryExtension) {
  TempDir dir;
  for (const char* ext : kExtensions)
    for (unsigned seed = 1; seed <= 8; ++seed)
      for (std::size_t size : {std::size_t(7), std::size_t(100), std::size_t(4096)})
        expectInputError(writeFile(dir, "g" + std::to_string(seed) + "_" + std::to_string(size) + ext, randomBytes(size, seed)));
}

TEST(BrokenFiles, GarbageAfterAValidMagic) {
  TempDir dir;
  expectInputError(writeFile(dir, "a.ply", "ply\n" + randomBytes(2000, 3)));
  expectInputError(writeFile(dir, "b.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + randomBytes(500, 4)),
                   "truncated");
  expectInputError(writeFile(dir, "c.pcd", "VERSION 0.7\n" + randomBytes(2000, 5)));
  expectInputError(writeFile(dir, "d.stl", "solid x\n" + randomBytes(2000, 6)));
  expectInputError(writeFile(dir, "e.obj", "v 1 2 3\n" + randomBytes(2000, 7)));
}

TEST(BrokenFiles, TextWithWrongColumnCount) {
  TempDir dir;
  std::string msg = expectInputError(writeFile(dir, "a.xyz", "1 2 3\n4 5 6\n7 8\n"), ":3");
  EXPECT_NE(msg.find("found 2"), std::string::npos) << msg;
  expectInputError(writeFile(dir, "b.xyz", "1 2 3 4\n"), ":1");
  expectInputError(writeFile(dir, "c.xyz", "1 2 3 0 0 1\n# c\n4 5 6\n"), ":3");
  expectInputError(writeFile(dir, "d.txt", "1 2 3\n1 2 3 4 5 6 7\n"), ":2");
}

TEST(BrokenFiles, TextWithANonNumber) {
  TempDir dir;
  std::string msg = expectInputError(writeFile(dir, "a.xyz", "1 2 3\n\n4 five 6\n"), ":3");
  EXPECT_NE(msg.find("'five' is not a number"), std::string::npos) << msg;
  expectInputError(writeFile(dir, "b.xyz", "1 2 3x\n"), ":1");
  expectInputError(writeFile(dir, "c.xyz", "1 2 --3\n"), ":1");
}

TEST(BrokenFiles, BinaryFileWithTextExtension) {
  TempDir dir;
  expectInputError(writeFile(dir, "a.xyz", plyBinary(samplePoints())), "binary");
  expectInputError(writeFile(dir, "b.txt", pcdBinary(samplePoints())), "binary");
  expectInputError(writeFile(dir, "c.obj", stlBinary(samplePoints())), "binary");
}

TEST(BrokenFiles, WrongFormatForTheExtension) {
  TempDir dir;
  expectInputError(writeFile(dir, "a.pcd", plyAscii(samplePoints())), "PCD");
  expectInputError(writeFile(dir, "b.ply", pcdAscii(samplePoints())), "PLY");
  expectInputError(writeFile(dir, "c.stl", objText(samplePoints())), "STL");
}

// Every prefix and many single-byte corruptions of valid binary files: each read either
// succeeds or throws InputError, whose error line (as the command line prints it) is valid,
// printable UTF-8 of bounded length however damaged the bytes it quotes. A crash or another
// exception fails the test.
void fuzz(const TempDir& dir, const std::string& name, const std::string& good, std::size_t step) {
  auto tryRead = [&](const std::string& bytes, const std::string& label) {
    const auto path = writeFile(dir, name, bytes);
    try {
      io::readScan(path);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << label;
      EXPECT_TRUE(isPrintableLine(errorLine(e.what()), kErrorLineChars)) << label;
    } catch (const std::exception& e) {
      ADD_FAILURE() << label << ": not an InputError: " << e.what();
    }
  };
  for (std::size_t cut = 1; cut < good.size(); cut += step) tryRead(good.substr(0, cut), name + " cut at " + std::to_string(cut));
  std::mt19937 rng(42);
  for (int i = 0; i < 150; ++i) {
    std::string bad = good;
    const std::size_t at = rng() % bad.size();
    bad[at] = static_cast<char>(rng() & 0xff);
    tryRead(bad, name + " byte " + std::to_string(at) + " changed");
  }
}

TEST(BrokenFiles, PrefixesAndCorruptionsNeverCrash) {
  TempDir dir;
  fuzz(dir, "f.ply", plyBinary(samplePoints()), 3);
  fuzz(dir, "f.pcd", pcdBinary(samplePoints()), 3);
  fuzz(dir, "a.ply", plyAscii(samplePoints()), 5);
  fuzz(dir, "a.pcd", pcdAscii(samplePoints()), 5);
  fuzz(dir, "f.stl", stlBinary(samplePoints()), 7);
  fuzz(dir, "f.obj", objText(samplePoints()), 5);
  fuzz(dir, "a.stl", stlAscii(samplePoints()), 11);
}

TEST(BrokenFiles, CorruptionsOfFilesFromTheWritersNeverCrash) {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud(6, 4);
  for (std::size_t i = 0; i < cloud.size(); ++i) cloud[i] = pcl::PointXYZ(float(i), 0.5f * float(i), 1.0f);
  const auto compressed = (dir / "src.pcd").string();
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(compressed, cloud), 0);
  fuzz(dir, "c.pcd", readTextFile(compressed), 5);
  Cloud points;
  for (int i = 0; i < 6; ++i) {
    pcl::PointNormal p;
    p.x = float(i); p.y = 1.0f; p.z = 0.25f * float(i);
    p.normal_x = 0.0f; p.normal_y = 0.0f; p.normal_z = 1.0f; p.curvature = 0.0f;
    points.push_back(p);
  }
  const auto pcl_ply = (dir / "src.ply").string();
  io::writeCloud(pcl_ply, points, true);  // PCL's writer: with its camera element
  fuzz(dir, "w.ply", readTextFile(pcl_ply), 9);
  geometry::TriangleMesh mesh = makeGridMesh(3, 1.0f);
  io::MeshExtras extras;
  extras.scalars.push_back({"s", std::vector<float>(mesh.vertices.size(), 0.5f)});
  extras.colors.assign(mesh.vertices.size(), {10, 20, 30});
  const auto mesh_ply = (dir / "srcm.ply").string();
  io::writeMesh(mesh_ply, mesh, extras);
  fuzz(dir, "m.ply", readTextFile(mesh_ply), 5);
}

}  // namespace
}  // namespace dingdent::test
