// Octree analysis benchmark: our complete analysis (three levels, triangle_area, s, auto
// threshold, per-triangle and per-vertex s) versus building a pcl::octree::OctreePointCloud
// with the level-L cell size over the same triangle centroids (setInputCloud +
// addPointsFromInputCloud only), side by side on 1 M and 10 M triangle meshes.
//
//   bench_octree_analysis [--sizes 1,10] [--repeat 3] [--level 7]
//
// Prints seconds (best of the repeats), the ratio PCL / ours, the time ratio 10M / 1M and our
// extra memory per triangle (our buffers' own count, and the peak-RSS growth measured after
// resetting VmHWM through /proc/self/clear_refs).
#include <pcl/octree/octree_pointcloud.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dingdent/analysis/octree_analysis.h"

using namespace dingdent;

namespace {

// A noisy, gently curved grid of about `triangles` triangles over 1000 x 1000 mm.
geometry::TriangleMesh::Ptr makeMesh(std::size_t triangles) {
  const int n = static_cast<int>(std::ceil(std::sqrt(triangles / 2.0))) + 1;
  const float h = 1000.0f / (n - 1);
  auto mesh = std::make_shared<geometry::TriangleMesh>();
  mesh->vertices.reserve(static_cast<std::size_t>(n) * n);
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.03f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = i * h, y = j * h;
      const float z = -((x - 500) * (x - 500) + 0.5f * (y - 500) * (y - 500)) / 4000.0f + noise(rng);
      mesh->vertices.emplace_back(x, y, z);
    }
  mesh->triangles.reserve(2 * static_cast<std::size_t>(n - 1) * (n - 1));
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      mesh->triangles.emplace_back(a, b, d);
      mesh->triangles.emplace_back(a, d, c);
    }
  return mesh;
}

long statusKb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t len = std::strlen(field);
  while (std::getline(in, line))
    if (line.compare(0, len, field) == 0) return std::stol(line.substr(len + 1));
  return -1;
}
bool resetPeakRss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  return static_cast<bool>(out);
}

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
// CPU time of the calling thread: what a single-threaded run costs, whatever else the
// machine is doing.
double threadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
// CPU time of the whole process (every thread).
double processCpu() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Row {
  std::size_t triangles = 0;
  double ours = 1e30, pcl = 1e30, ours_1t = 1e30, ours_cpu = 1e30, pcl_cpu = 1e30;
  double ours_parallel_cpu = 0;  // process CPU seconds of the fastest all-threads run
  double bytes_own = 0, bytes_rss = 0;
  int level = 0;
  double cell = 0;
  std::size_t nodes = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes = {1, 10};
  int repeat = 3, level = 7;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--level")) level = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--sizes")) {
      sizes.clear();
      std::stringstream ss(argv[i + 1]);
      std::string item;
      while (std::getline(ss, item, ',')) sizes.push_back(std::stoul(item));
    }
  }
  std::vector<Row> rows;
  for (std::size_t millions : sizes) {
    Row row;
    geometry::TriangleMesh::ConstPtr mesh = makeMesh(millions * 1000000);
    row.triangles = mesh->triangleCount();
    pcl::PointCloud<pcl::PointXYZ>::Ptr centroids(new pcl::PointCloud<pcl::PointXYZ>);
    centroids->resize(mesh->triangleCount());
    for (std::size_t t = 0; t < mesh->triangleCount(); ++t) {
      const Eigen::Vector3f c = mesh->centroid(t);
      (*centroids)[t] = pcl::PointXYZ(c.x(), c.y(), c.z());
    }
    for (int r = 0; r < repeat; ++r) {
      for (int threads : {0, 1}) {
        analysis::OctreeAnalysis a;
        a.setInputMesh(mesh);
        a.setAnalysisLevel(level);
        a.setNumberOfThreads(threads);
        const long rss0 = statusKb("VmRSS:");
        const bool reset = resetPeakRss();
        analysis::OctreeAnalysisResult result;
        const double c0 = threadCpu(), p0 = processCpu();
        const auto t0 = std::chrono::steady_clock::now();
        a.compute(result);
        const auto t1 = std::chrono::steady_clock::now();
        const double c1 = threadCpu(), p1 = processCpu();
        const long hwm = statusKb("VmHWM:");
        if (threads == 0) {
          if (seconds(t0, t1) < row.ours) row.ours_parallel_cpu = p1 - p0;
          row.ours = std::min(row.ours, seconds(t0, t1));
          row.bytes_own = static_cast<double>(result.peak_bytes) / row.triangles;
          if (reset && r == 0) row.bytes_rss = (hwm - rss0) * 1024.0 / row.triangles;
          row.level = result.analysis_level;
          row.cell = result.cellSize(result.analysis_level);
          row.nodes = result.level(level)->nodes.size();
          if (r == repeat - 1) {
            std::fprintf(stderr, "  phases (%zu triangles):", row.triangles);
            for (const auto& [name, sec] : result.phase_seconds) std::fprintf(stderr, " %s %.3f", name.c_str(), sec);
            std::fprintf(stderr, "\n");
          }
        } else {
          row.ours_1t = std::min(row.ours_1t, seconds(t0, t1));
          row.ours_cpu = std::min(row.ours_cpu, c1 - c0);
        }
      }
      {
        pcl::octree::OctreePointCloud<pcl::PointXYZ> tree(row.cell > 0 ? row.cell : 1000.0 / (1 << level));
        const double c0 = threadCpu();
        const auto t0 = std::chrono::steady_clock::now();
        tree.setInputCloud(centroids);
        tree.addPointsFromInputCloud();
        const auto t1 = std::chrono::steady_clock::now();
        const double c1 = threadCpu();
        row.pcl = std::min(row.pcl, seconds(t0, t1));
        row.pcl_cpu = std::min(row.pcl_cpu, c1 - c0);
      }
    }
    rows.push_back(row);
    std::fprintf(stderr, "%zu triangles done\n", row.triangles);
  }
  std::printf("| triangles | level (cell mm) | level-L nodes | ours s (all threads) | ours s (1 thread) | PCL octree build s | PCL / ours (all threads) | PCL / ours (1 thread) | CPU s ours 1 thread / PCL | our bytes/triangle (own buffers) | peak RSS growth bytes/triangle |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %zu | %d (%.2f) | %zu | %.3f | %.3f | %.3f | %.2f | %.2f | %.3f / %.3f | %.1f | %.1f |\n", r.triangles, r.level,
                r.cell, r.nodes, r.ours, r.ours_1t, r.pcl, r.pcl / r.ours, r.pcl / r.ours_1t, r.ours_cpu, r.pcl_cpu,
                r.bytes_own, r.bytes_rss);
  if (rows.size() >= 2)
    std::printf("\n");
  for (const Row& r : rows)
    std::printf("%zu triangles, all-threads run: %.3f s wall, %.3f s CPU of all threads (%.2f cores busy on average)\n",
                r.triangles, r.ours, r.ours_parallel_cpu, r.ours_parallel_cpu / r.ours);
  if (rows.size() >= 2)
    std::printf("time ratio %zu / %zu triangles: ours %.2f (1 thread %.2f, CPU %.2f), PCL %.2f (CPU %.2f)\n",
                rows.back().triangles, rows.front().triangles, rows.back().ours / rows.front().ours,
                rows.back().ours_1t / rows.front().ours_1t, rows.back().ours_cpu / rows.front().ours_cpu,
                rows.back().pcl / rows.front().pcl, rows.back().pcl_cpu / rows.front().pcl_cpu);
  return 0;
}
