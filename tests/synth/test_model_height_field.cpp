// The car model reader (.npz of .npy arrays) and the panel height field rasterized from it:
// ../shared/data/ferrari_parts.npz when present (skipped visibly otherwise), and small
// hand-made files for the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>

#include "dingdent/common/error.h"
#include "dingdent/synth/model_height_field.h"
#include "dingdent/synth/npz_model.h"
#include "dingdent/synth/panel_surface.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace dingdent::synth;

namespace {
constexpr const char* kFerrari = "ferrari_parts.npz";

std::string ferrariPath() { return (dingdent::test::sharedDataDir() / kFerrari).string(); }

// One shared read of the model for every test here (it takes a fraction of a second).
const TriangleModel& ferrari() {
  static const TriangleModel model = readNpzModel(ferrariPath());
  return model;
}

// The left door's plain skin below its shoulder line, above the sill: gently crowned.
ModelView leftDoor(double smoothing_mm = 1.5) {
  ModelView v;
  v.file = ferrariPath();
  v.part = "body";
  v.outside = {0, -1, 0};
  v.up = {0, 0, 1};
  v.center_mm = {-150, -1000, 580};
  v.size_mm = {300, 120};
  v.grid_mm = 0.5;
  v.smoothing_mm = smoothing_mm;
  return v;
}

// What a malformed zip's central directory may claim instead of the truth (0: the truth).
struct CentralLies {
  unsigned method = 0, compressed = 0, uncompressed = 0, offset = 0;
  bool lie = false;
  std::string extra;  // the central header's extra field
};

// A zip of stored (uncompressed) entries; the reader does not check CRCs.
void writeStoredZip(const fs::path& path, const std::vector<std::pair<std::string, std::string>>& entries,
                    const CentralLies& lies = {}) {
  std::string out, central;
  auto le16 = [](std::string& s, unsigned v) { s += char(v & 255); s += char((v >> 8) & 255); };
  auto le32 = [&](std::string& s, unsigned v) { le16(s, v & 0xffff); le16(s, v >> 16); };
  for (const auto& [name, data] : entries) {
    const unsigned offset = static_cast<unsigned>(out.size());
    le32(out, 0x04034b50); le16(out, 20); le16(out, 0); le16(out, 0); le16(out, 0); le16(out, 0);
    le32(out, 0); le32(out, static_cast<unsigned>(data.size())); le32(out, static_cast<unsigned>(data.size()));
    le16(out, static_cast<unsigned>(name.size())); le16(out, 0);
    out += name + data;
    le32(central, 0x02014b50); le16(central, 20); le16(central, 20); le16(central, 0);
    le16(central, lies.lie ? lies.method : 0);
    le16(central, 0); le16(central, 0); le32(central, 0);
    le32(central, lies.lie ? lies.compressed : static_cast<unsigned>(data.size()));
    le32(central, lies.lie ? lies.uncompressed : static_cast<unsigned>(data.size()));
    le16(central, static_cast<unsigned>(name.size())); le16(central, static_cast<unsigned>(lies.extra.size()));
    le16(central, 0); le16(central, 0);
    le16(central, 0); le32(central, 0); le32(central, lies.lie ? lies.offset : offset);
    central += name + lies.extra;
  }
  const unsigned cd = static_cast<unsigned>(out.size());
  out += central;
  le32(out, 0x06054b50); le16(out, 0); le16(out, 0);
  le16(out, static_cast<unsigned>(entries.size())); le16(out, static_cast<unsigned>(entries.size()));
  le32(out, static_cast<unsigned>(central.size())); le32(out, cd); le16(out, 0);
  std::ofstream(path, std::ios::binary) << out;
}

std::string npy(const std::string& descr, const std::string& shape, const std::string& data) {
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64) header += ' ';
  header += '\n';
  std::string out = std::string("\x93NUMPY\x01\x00", 8);
  out += char(header.size() & 255);
  out += char(header.size() >> 8);
  return out + header + data;
}

template <typename T>
std::string bytesOf(std::initializer_list<T> values) {
  std::string s;
  for (T v : values) s.append(reinterpret_cast<const char*>(&v), sizeof(T));
  return s;
}

// A one-triangle model in ferrari_parts.npz's layout.
std::vector<std::pair<std::string, std::string>> tinyModel(int third_vertex = 2) {
  return {{"vq.npy", npy("<i4", "(3, 3)", bytesOf<std::int32_t>({0, 0, 0, 100, 0, 0, 0, 100, 0}))},
          {"step.npy", npy("<f8", "()", bytesOf<double>({0.5}))},
          {"normals.npy", npy("<i2", "(3, 3)", bytesOf<std::int16_t>({0, 0, 32767, 0, 0, 32767, 0, 0, 32767}))},
          {"faces.npy", npy("<i4", "(1, 3)", bytesOf<std::int32_t>({0, 1, third_vertex}))},
          {"face_part.npy", npy("<i2", "(1,)", bytesOf<std::int16_t>({0}))},
          {"part_names.npy", npy("<U4", "(1,)", bytesOf<std::uint32_t>({'b', 'o', 'd', 'y'}))}};
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const dingdent::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}
}  // namespace

TEST(NpzModel, ReadsAHandMadeStoredFile) {
  dingdent::test::TempDir dir;
  writeStoredZip(dir / "tiny.npz", tinyModel());
  const TriangleModel m = readNpzModel((dir / "tiny.npz").string());
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_DOUBLE_EQ(m.positions[1].x(), 50.0);  // 100 x step 0.5
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(m.part_names, std::vector<std::string>{"body"});
  EXPECT_NEAR(m.normals[0].z(), 1.0f, 1e-6f);
}

TEST(NpzModel, MissingOrGarbledFilesAreInputErrorsNamingTheFile) {
  dingdent::test::TempDir dir;
  const std::string missing = (dir / "nope.npz").string();
  EXPECT_NE(errorOf([&] { readNpzModel(missing); }).find(missing + ": model file does not exist"), std::string::npos);

  dingdent::test::writeTextFile(dir / "garbage.npz", "this is not a zip file at all, just text\n");
  const std::string garbage = (dir / "garbage.npz").string();
  EXPECT_NE(errorOf([&] { readNpzModel(garbage); }).find(garbage + ": not a zip"), std::string::npos);

  writeStoredZip(dir / "bad_index.npz", tinyModel(7));
  EXPECT_NE(errorOf([&] { readNpzModel((dir / "bad_index.npz").string()); }).find("names vertex 7 of 3"), std::string::npos);

  auto no_faces = tinyModel();
  no_faces.erase(no_faces.begin() + 3);
  writeStoredZip(dir / "no_faces.npz", no_faces);
  EXPECT_NE(errorOf([&] { readNpzModel((dir / "no_faces.npz").string()); }).find("no array 'faces'"), std::string::npos);

  auto truncated = tinyModel();
  truncated[0].second.resize(truncated[0].second.size() - 4);
  writeStoredZip(dir / "truncated.npz", truncated);
  EXPECT_NE(errorOf([&] { readNpzModel((dir / "truncated.npz").string()); }).find("data bytes"), std::string::npos);

  // A real file cut in half: the central directory is gone.
  if (!dingdent::test::sharedDataDir().empty() && fs::exists(ferrariPath())) {
    std::ifstream in(ferrariPath(), std::ios::binary);
    std::string head(1 << 20, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    std::ofstream(dir / "half.npz", std::ios::binary) << head;
    EXPECT_NE(errorOf([&] { readNpzModel((dir / "half.npz").string()); }).find("not a zip"), std::string::npos);
  }
}

// Files made to break a reader (found by review with ASan): each is one InputError naming the
// file, never a crash, a read past the buffer or an allocation of what the header claims.
TEST(NpzModel, HostileHeadersAreInputErrorsNotCrashes) {
  dingdent::test::TempDir dir;
  auto expectError = [&](const std::string& file, const std::string& what) {
    const std::string path = (dir / file).string();
    const std::string e = errorOf([&] { readNpzModel(path); });
    EXPECT_EQ(e.rfind(path, 0), 0u) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  // A shape whose byte count wraps 64 bits to the 0 bytes it holds.
  auto wraps = tinyModel();
  wraps[0].second = npy("<i4", "(4611686018427387904, 3)", "");
  writeStoredZip(dir / "wraps.npz", wraps);
  expectError("wraps.npz", "too large to be real");
  auto names = tinyModel();
  names[5].second = npy("<U4", "(4611686018427387904,)", "");
  writeStoredZip(dir / "names.npz", names);
  expectError("names.npz", "too large to be real");
  // A header that ends after 'fortran_order':.
  auto header = tinyModel();
  {
    const std::string h = "{'descr': '<i4', 'shape': (3, 3), 'fortran_order':";
    header[0].second = std::string("\x93NUMPY\x01\x00", 8) + char(h.size()) + char(0) + h + std::string(36, '\0');
  }
  writeStoredZip(dir / "header.npz", header);
  expectError("header.npz", "malformed .npy header");
  // A deflate entry of a few bytes that claims 4 GB.
  CentralLies huge;
  huge.lie = true;
  huge.method = 8;
  huge.compressed = 16;
  huge.uncompressed = 0xF0000000u;
  writeStoredZip(dir / "huge.npz", {tinyModel()[0]}, huge);
  expectError("huge.npz", "sizes do not fit");
  // Zip64 fields that point past the extra block, and a local header offset near 2^64.
  CentralLies overrun;
  overrun.lie = true;
  overrun.compressed = overrun.uncompressed = overrun.offset = 0xffffffffu;
  overrun.extra = bytesOf<std::uint16_t>({1, 24});
  writeStoredZip(dir / "overrun.npz", {tinyModel()[0]}, overrun);
  expectError("overrun.npz", "corrupt zip extra field");
  CentralLies far = overrun;
  far.extra = bytesOf<std::uint16_t>({1, 24}) + bytesOf<std::uint64_t>({60, 60, 0xFFFFFFFFFFFFFFF0ull});
  writeStoredZip(dir / "far.npz", {tinyModel()[0]}, far);
  expectError("far.npz", "corrupt zip entry");
}

TEST(NpzModel, ReadsTheFerrari) {
  DINGDENT_REQUIRE_SHARED_DATA(kFerrari);
  const auto arrays = readNpz(ferrariPath());
  ASSERT_TRUE(arrays.count("vq"));
  EXPECT_EQ(arrays.at("vq").shape, (std::vector<std::size_t>{337834, 3}));
  EXPECT_EQ(arrays.at("faces").shape, (std::vector<std::size_t>{358788, 3}));
  EXPECT_EQ(arrays.at("part_names").dtype, "<U19");

  const TriangleModel& m = ferrari();
  EXPECT_EQ(m.positions.size(), 337834u);
  EXPECT_EQ(m.faces.size(), 358788u);
  ASSERT_EQ(m.part_names.size(), 51u);
  EXPECT_EQ(m.part_names[16], "body");
  EXPECT_EQ(m.partIds("body"), std::vector<int>{16});
  EXPECT_EQ(m.partIds("tire").size(), 4u);
  std::size_t body = 0;
  for (int p : m.face_part) body += p == 16;
  EXPECT_EQ(body, 80566u);
  // Millimetres: the car is about 4.52 m long, its sides at y ~ +-1000.
  double xmin = 1e9, xmax = -1e9;
  for (const auto& p : m.positions) xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
  EXPECT_NEAR(xmax - xmin, 4520.0, 60.0);
}

TEST(ModelHeightField, LeftDoorIsAFiniteCoveredContinuousHeightField) {
  DINGDENT_REQUIRE_SHARED_DATA(kFerrari);
  for (double smoothing : {0.0, 1.5}) {
    const ModelHeightField field(ferrari(), leftDoor(smoothing));
    EXPECT_GT(field.stats().triangles, 20u);
    EXPECT_DOUBLE_EQ(field.stats().coverage, 1.0) << "the door skin has no opening there";
    EXPECT_EQ(field.stats().jumps, 0u);
    EXPECT_NEAR(field.height({0, 0}), 0.0, 1e-9) << "the origin sits on the surface";
    // Continuity across the model's triangle edges: on the flat-ish skin, the height between
    // neighbouring grid nodes changes by the slope, never by a step; the change of that change
    // (second difference) stays below the scanner's 0.05 mm noise (measured: 0.034 mm raw, from the
    // facet edges and the vertex grid; 0.0074 mm after the 1.5 mm Gaussian).
    double worst = 0.0, crown = 0.0;
    for (int j = 2; j + 2 < field.ny(); ++j)
      for (int i = 2; i + 2 < field.nx(); ++i) {
        const double h = field.nodeHeight(i, j);
        ASSERT_TRUE(std::isfinite(h));
        const double dx = field.nodeHeight(i + 1, j) - 2 * h + field.nodeHeight(i - 1, j);
        const double dy = field.nodeHeight(i, j + 1) - 2 * h + field.nodeHeight(i, j - 1);
        worst = std::max({worst, std::abs(dx), std::abs(dy)});
        crown = std::max(crown, std::abs(h));
      }
    EXPECT_LT(worst, smoothing > 0 ? 0.01 : 0.05) << "smoothing " << smoothing;
    std::cout << "smoothing " << smoothing << " mm: largest second difference " << worst << " mm, crown " << crown << " mm\n";
    EXPECT_GT(crown, 1.0) << "a door is crowned, not flat";
    EXPECT_LT(crown, 60.0);
  }
}

TEST(ModelHeightField, PanelSurfaceUsesItAndStopsAtOpenings) {
  DINGDENT_REQUIRE_SHARED_DATA(kFerrari);
  PanelShape shape;
  shape.type = ShapeType::Model;
  shape.model = std::make_shared<const ModelHeightField>(ferrari(), leftDoor());
  PanelOutline outline;
  outline.size_mm = {300, 200};
  Deformation d;
  d.type = DeformationType::Dent;
  d.position = {20, -30};
  d.diameter_mm = 20;
  d.depth_mm = 1.0;
  const PanelSurface surface(shape, outline, {}, {d});
  EXPECT_NEAR(surface.undeformedHeight({50, 40}), shape.model->height({50, 40}), 1e-12);
  // The dent is pressed in by its depth along the undeformed normal.
  const Eigen::Vector3d n = surface.undeformedNormal(d.position);
  EXPECT_NEAR((surface.undeformedPoint(d.position) - surface.point(d.position)).dot(n), 1.0, 1e-3);
  EXPECT_TRUE(surface.contains({0, 0}));

  // The door's rear half: the lock is a hole in the body (12 mm, at about [90, 15]).
  ModelView door = leftDoor();
  door.center_mm = {320, -1000, 660};
  door.size_mm = {440, 320};
  const ModelHeightField scoop(ferrari(), door);
  EXPECT_FALSE(scoop.covered({90, 15}));
  EXPECT_LT(scoop.stats().coverage, 1.0);
  bool saw_hole = false;
  for (int j = 0; j < scoop.ny() && !saw_hole; j += 10)
    for (int i = 0; i < scoop.nx() && !saw_hole; i += 10)
      if (!scoop.nodeCovered(i, j) && !scoop.covered(scoop.nodePosition(i, j))) saw_hole = true;
  EXPECT_TRUE(saw_hole);
}

TEST(ModelHeightField, ACropOffThePartIsAnInputError) {
  DINGDENT_REQUIRE_SHARED_DATA(kFerrari);
  ModelView v = leftDoor();
  v.center_mm = {6000, -1000, 600};  // beyond the car's tail
  EXPECT_NE(errorOf([&] { ModelHeightField f(ferrari(), v); }).find("no surface of part 'body' in the crop"),
            std::string::npos);
  v = leftDoor();
  v.part = "bonnet";
  EXPECT_NE(errorOf([&] { ModelHeightField f(ferrari(), v); }).find("no part named 'bonnet'"), std::string::npos);
}
