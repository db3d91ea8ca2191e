// Ball-pivoting benchmark helper. Subcommands (run.sh drives them):
//   generate OUTDIR [STEREO.pcd]   writes panel_100k.ply, panel_1m.ply, panel_4m.ply (noisy,
//                                  doubly curved panels with exact normals) and, when given,
//                                  stereo.ply (the scan in mm, normals toward the origin)
//   mesh CLOUD.ply THREADS [F1,F2,...]  meshes with dingdent's BallPivoting (radius factors,
//                                  default 1.5,3), prints one line of key=value figures
//   analyze CLOUD.ply TRIANGLES.i32    topology of a peer's triangles (int32 triples)
// PLY files here are binary little endian with float x y z nx ny nz, one layout only.
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/filter.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/surface/ball_pivoting.h"

namespace {
using dingdent::Cloud;
using dingdent::CloudPtr;

void writePly(const std::string& path, const Cloud& cloud) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << "ply\nformat binary_little_endian 1.0\nelement vertex " << cloud.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
       "end_header\n";
  std::vector<float> buf;
  buf.reserve(6 * cloud.size());
  for (const auto& p : cloud) {
    buf.insert(buf.end(), {p.x, p.y, p.z, p.normal_x, p.normal_y, p.normal_z});
  }
  f.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size() * sizeof(float)));
}

CloudPtr readPly(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::size_t n = 0;
  while (std::getline(f, line)) {
    if (line.rfind("element vertex ", 0) == 0) n = std::stoul(line.substr(15));
    if (line == "end_header") break;
  }
  std::vector<float> buf(6 * n);
  f.read(reinterpret_cast<char*>(buf.data()), std::streamsize(buf.size() * sizeof(float)));
  if (!f) throw std::runtime_error("truncated " + path);
  auto cloud = std::make_shared<Cloud>();
  cloud->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = (*cloud)[i];
    p.x = buf[6 * i]; p.y = buf[6 * i + 1]; p.z = buf[6 * i + 2];
    p.normal_x = buf[6 * i + 3]; p.normal_y = buf[6 * i + 4]; p.normal_z = buf[6 * i + 5];
    p.curvature = 0.0f;
  }
  return cloud;
}

// A doubly curved panel (crown radii 1500 mm and 4000 mm) sampled on a jittered grid of
// spacing 0.85 mm whose density varies by +-20% across the panel, Gaussian noise of 0.05 mm
// along the normal, exact normals.
CloudPtr makePanel(std::size_t points, unsigned seed) {
  const double s0 = 0.85;
  const double area = double(points) * s0 * s0;
  const double height = std::sqrt(area / 1.43), width = 1.43 * height;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.35, 0.35);
  std::normal_distribution<double> noise(0.0, 0.05);
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points + points / 10);
  double x = -0.5 * width;
  while (x < 0.5 * width) {
    const double s = s0 * (1.0 + 0.2 * std::sin(3.0 * x / width * M_PI));
    for (double y = -0.5 * height; y < 0.5 * height; y += s) {
      const double px = x + jitter(rng) * s, py = y + jitter(rng) * s;
      const double rx = 1500.0, ry = 4000.0;
      const double z = -(px * px / (2 * rx) + py * py / (2 * ry));
      Eigen::Vector3d n(px / rx, py / ry, 1.0);
      n.normalize();
      const double d = noise(rng);
      pcl::PointNormal p;
      p.x = float(px + d * n.x()); p.y = float(py + d * n.y()); p.z = float(z + d * n.z());
      p.normal_x = float(n.x()); p.normal_y = float(n.y()); p.normal_z = float(n.z());
      p.curvature = 0.0f;
      cloud->push_back(p);
    }
    x += s;
  }
  return cloud;
}

CloudPtr stereoCloud(const std::string& pcd) {
  pcl::PointCloud<pcl::PointXYZ> raw;
  if (pcl::io::loadPCDFile(pcd, raw) != 0) throw std::runtime_error("cannot read " + pcd);
  raw.is_dense = false;
  auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<int> kept;
  pcl::removeNaNFromPointCloud(raw, *xyz, kept);
  for (auto& p : *xyz) { p.x *= 1000.0f; p.y *= 1000.0f; p.z *= 1000.0f; }
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(xyz);
  ne.setKSearch(20);
  ne.setViewPoint(0.0f, 0.0f, 0.0f);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  auto cloud = std::make_shared<Cloud>();
  for (std::size_t i = 0; i < xyz->size(); ++i) {
    const auto& n = normals[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z)) continue;
    pcl::PointNormal p;
    p.x = (*xyz)[i].x; p.y = (*xyz)[i].y; p.z = (*xyz)[i].z;
    p.normal_x = n.normal_x; p.normal_y = n.normal_y; p.normal_z = n.normal_z;
    p.curvature = 0.0f;
    cloud->push_back(p);
  }
  return cloud;
}

void printTopology(const dingdent::geometry::TriangleMesh& mesh) {
  const auto t = dingdent::geometry::analyzeTopology(mesh);
  std::cout << " triangles=" << t.triangles << " boundary_edges=" << t.boundary_edges
            << " non_manifold_edges=" << t.non_manifold_edges << " inconsistent_edges=" << t.inconsistent_edges
            << " area=" << t.area;
}

std::vector<double> parseList(const std::string& s) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stod(item));
  return out;
}

int run(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "generate" && argc >= 3) {
    const std::string dir = argv[2];
    const std::pair<const char*, std::size_t> sizes[] = {{"panel_100k", 100000}, {"panel_1m", 1000000}, {"panel_4m", 4000000}};
    unsigned seed = 1;
    for (const auto& [name, n] : sizes) {
      const auto cloud = makePanel(n, seed++);
      writePly(dir + "/" + name + ".ply", *cloud);
      std::cout << name << " points=" << cloud->size() << "\n";
    }
    if (argc >= 4) {
      const auto cloud = stereoCloud(argv[3]);
      writePly(dir + "/stereo.ply", *cloud);
      std::cout << "stereo points=" << cloud->size() << "\n";
    }
    return 0;
  }
  if (cmd == "mesh" && argc >= 4) {
    const auto cloud = readPly(argv[2]);
    dingdent::surface::BallPivoting bpa;
    bpa.setInputCloud(cloud);
    bpa.setNumberOfThreads(static_cast<unsigned>(std::stoul(argv[3])));
    if (argc >= 5) bpa.setRadiusFactors(parseList(argv[4]));
    dingdent::geometry::TriangleMesh mesh;
    const auto t0 = std::chrono::steady_clock::now();
    bpa.reconstruct(mesh);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "seconds=" << sec << " points=" << cloud->size() << " radii=";
    for (std::size_t i = 0; i < bpa.stats().radii.size(); ++i) std::cout << (i ? "," : "") << bpa.stats().radii[i];
    const auto& st = bpa.stats();
    std::cout << " slabs=" << st.slabs << " seeds=" << st.seeds << " unused=" << st.unused_points << " t_setup=" << st.seconds_setup << " t_slabs=" << st.seconds_slabs
              << " t_stitch=" << st.seconds_stitch << " t_larger=" << st.seconds_larger_radii;
    printTopology(mesh);
    std::cout << "\n";
    return 0;
  }
  if (cmd == "analyze" && argc >= 4) {
    const auto cloud = readPly(argv[2]);
    std::ifstream f(argv[3], std::ios::binary | std::ios::ate);
    if (!f) throw std::runtime_error(std::string("cannot read ") + argv[3]);
    const std::size_t bytes = static_cast<std::size_t>(f.tellg());
    f.seekg(0);
    std::vector<std::int32_t> idx(bytes / 4);
    f.read(reinterpret_cast<char*>(idx.data()), std::streamsize(idx.size() * 4));
    dingdent::geometry::TriangleMesh mesh;
    for (const auto& p : *cloud) mesh.vertices.emplace_back(p.x, p.y, p.z);
    for (std::size_t i = 0; i + 2 < idx.size(); i += 3) mesh.triangles.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
    printTopology(mesh);
    std::cout << "\n";
    return 0;
  }
  std::cerr << "usage: bench_ball_pivoting generate OUTDIR [STEREO.pcd] | mesh CLOUD.ply THREADS [F1,F2] | "
               "analyze CLOUD.ply TRIANGLES.i32\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench_ball_pivoting: " << e.what() << "\n";
    return 1;
  }
}
