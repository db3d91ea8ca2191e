// One allocator for pcl::PointCloud on both sides of the boundary with the system's PCL.
//
// Debian 12's PCL 1.13 is compiled as C++14. There Eigen's EIGEN_MAKE_ALIGNED_OPERATOR_NEW
// (inside PCL_MAKE_ALIGNED_OPERATOR_NEW) gives pcl::PointCloud<T> a class operator new and
// delete on malloc and free. Compiled as C++17, Eigen leaves the macro empty (the language
// aligns `new` by itself), so our code would see the same class with the global operator
// new/delete instead: two definitions of one class (an ODR violation). A cloud allocated
// inside libpcl_io and freed through a shared_ptr deleter instantiated in our code is then
// freed with the wrong operator delete. pcl::io::vtk2mesh does that on every OBJ and STL
// read: its shared_ptr's control block takes the executable's copy of the deleter (the
// dynamic linker binds every library to it). glibc forgives the mismatch; AddressSanitizer
// reports "alloc-dealloc-mismatch (malloc vs operator delete)". CMakeLists.txt therefore
// defines EIGEN_HAS_CXX17_OVERALIGN=0, as PCL 1.14 does itself for C++17 users of a C++14 PCL.
//
// This test program replaces the global operator new and delete with ones that mark the
// blocks they hand out, so a block that reaches the global operator delete without having
// come from the global operator new is counted. Its own executable: the replacement must not
// change how the other io tests allocate.
#include <gtest/gtest.h>
#include <pcl/PolygonMesh.h>
#include <pcl/io/vtk_lib_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#include "dingdent/io/scan_reader.h"
#include "test_support.h"

namespace {

constexpr std::size_t kHeader = 16;                  // keeps malloc's 16-byte alignment
constexpr std::uint64_t kMark = 0x746e65646764696eULL;  // "dingdent" read backwards
std::atomic<long> g_foreign_deletes{0};

void* allocate(std::size_t size) {
  void* block = std::malloc(size + kHeader);
  if (!block) throw std::bad_alloc();
  std::memcpy(block, &kMark, sizeof kMark);
  return static_cast<char*>(block) + kHeader;
}

void* allocateNoThrow(std::size_t size) noexcept {
  void* block = std::malloc(size + kHeader);
  if (!block) return nullptr;
  std::memcpy(block, &kMark, sizeof kMark);
  return static_cast<char*>(block) + kHeader;
}

// The bytes in front of a foreign block are its allocator's (glibc's chunk header, or
// AddressSanitizer's redzone): read them without instrumentation.
__attribute__((no_sanitize_address)) bool markedByUs(void* p) {
  std::uint64_t word = 0;
  std::memcpy(&word, static_cast<char*>(p) - kHeader, sizeof word);
  return word == kMark;
}

__attribute__((no_sanitize_address)) void release(void* p) noexcept {
  if (!p) return;
  if (markedByUs(p)) {
    char* block = static_cast<char*>(p) - kHeader;
    std::memset(block, 0, sizeof kMark);
    std::free(block);
  } else {
    // Not ours: in this program only malloc (Eigen's class operator new, in PCL) hands out
    // such blocks, so free is what releases it.
    g_foreign_deletes.fetch_add(1);
    std::free(p);
  }
}

}  // namespace

// The non-aligned forms; the aligned ones (std::align_val_t) keep their own pair.
void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocateNoThrow(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocateNoThrow(size); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }

namespace dingdent::test {
namespace {

const char* kTriangleStl =
    "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
    "endloop\nendfacet\nendsolid t\n";
const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// A block from malloc, hidden from the compiler's new/delete pairing analysis.
__attribute__((noinline)) void* mallocBlock(std::size_t size) { return std::malloc(size); }

TEST(PclAllocator, TheCheckSeesABlockThatDidNotComeFromOperatorNew) {
  const long before = g_foreign_deletes.load();
  ::operator delete(mallocBlock(32));
  EXPECT_EQ(g_foreign_deletes.load() - before, 1) << "the replacement operator delete does not see foreign blocks";
  delete new int(7);
  EXPECT_EQ(g_foreign_deletes.load() - before, 1) << "a block of the global operator new counted as foreign";
}

// `ours` makes sure this executable has its own copy of the deleter of
// shared_ptr<PointCloud<PointXYZ>> (the io module has one too): the copy PCL's code then uses.
TEST(PclAllocator, ACloudThatPclAllocatesIsFreedWithTheOperatorDeleteThatMatches) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr ours(new pcl::PointCloud<pcl::PointXYZ>);
  ours->resize(3);
  TempDir dir;
  writeTextFile(dir / "t.stl", kTriangleStl);
  const long before = g_foreign_deletes.load();
  pcl::PolygonMesh mesh;
  ASSERT_EQ(pcl::io::loadPolygonFileSTL((dir / "t.stl").string(), mesh), 3);
  EXPECT_EQ(mesh.polygons.size(), 1u);
  EXPECT_EQ(g_foreign_deletes.load() - before, 0)
      << "pcl::io::vtk2mesh's cloud (malloc, Eigen's class operator new in PCL) reached the global operator "
         "delete: this build's pcl::PointCloud does not allocate like the system's PCL (EIGEN_HAS_CXX17_OVERALIGN)";
  const long after_read = g_foreign_deletes.load();
  ours.reset();
  EXPECT_EQ(g_foreign_deletes.load() - after_read, 0) << "our own cloud";
}

TEST(PclAllocator, ReadingObjAndStlFreesEveryBlockWithItsOwnAllocator) {
  TempDir dir;
  writeTextFile(dir / "t.stl", kTriangleStl);
  writeTextFile(dir / "t.obj", kTriangleObj);
  const long before = g_foreign_deletes.load();
  for (const char* name : {"t.stl", "t.obj"}) {
    const io::Scan scan = io::readScan((dir / name).string());
    ASSERT_TRUE(scan.mesh) << name;
    EXPECT_EQ(scan.mesh->triangles.size(), 1u) << name;
    EXPECT_EQ(scan.cloud->size(), 3u) << name;
  }
  EXPECT_EQ(g_foreign_deletes.load() - before, 0);
}

}  // namespace
}  // namespace dingdent::test
