#pragma once
// Dings and dents pushed into a real scan: the corpus's real sensor noise. A real organised
// stereo scan (such as ../shared/data/table_scene_mug_stereo_textured.pcd: 640 x 480, metres,
// NaN where the stereo found no match) keeps its own noise, ripple, holes and other objects;
// only the points of its dominant plane inside each chosen footprint move.
//
// The method:
//   - read the PCD with PCL into pcl::PointXYZ (organisation and NaNs kept), scale to mm by
//     `unit_scale` (each coordinate as float(double(file value) x unit_scale));
//   - the dominant plane: PCL's RANSAC (pcl::RandomSampleConsensus on a
//     SampleConsensusModelPlane, what SACSegmentation with SACMODEL_PLANE / SAC_RANSAC runs,
//     without linking pcl_segmentation; PCL's fixed sampler seed; `plane_threshold_mm`), then
//     twice a least-squares refit (the inliers' centroid and smallest principal axis) with
//     the inliers re-selected by the same threshold; the normal
//     is oriented toward the sensor (the PCD's sensor origin, which is the viewpoint);
//   - in-plane coordinates (s, t) of every inlier; a raster of probe points (`probe_step_mm`)
//     on the plane, a probe covered when an inlier lies within `probe_reach_mm` of it in-plane;
//   - per defect, from the seed (synth::Random): diameter, depth, type (ding with
//     probability `ding_share`), profile (uniform over `profiles`), then centres drawn
//     uniformly over the inliers' in-plane bounding box until one is accepted: at least
//     `min_coverage` of the probes over the footprint disc widened by `margin_mm` are covered,
//     every one of the eight 45-degree sectors of the margin ring (footprint rim .. rim +
//     margin) is at least half covered (away from the plane's data border and from holes
//     and objects on any side), an inlier lies within 1 mm of the centre, and every other
//     footprint is at least `min_gap_mm` away rim to rim. When a defect finds no place in
//     `max_attempts` draws, InputError(file, ...) says how many of `count` fitted;
//   - every inlier inside a footprint moves along the fitted plane's normal (toward the sensor
//     for a ding) by Deformation::displacement of its in-plane offset; every other point,
//     the other objects' and the plane's outliers included, is left exactly as read;
//   - the noise: `pixel_noise_mm` is the RMS residual of the (undeformed) inliers to a plane
//     fitted per 8 x 8 pixel block (per 8 x 8 mm in-plane cell for an unorganised file;
//     blocks with at least 16 inliers; degrees of freedom corrected, sum r^2 / sum (n - 3)):
//     the sample-to-sample noise, ripple removed. `ripple_rms_mm` is the inliers' RMS
//     residual to the one fitted plane: ripple and noise together. The truth's noise_sigma_mm
//     is the pixel noise (what the detector sees between neighbouring samples).
//
// The truth: per defect its type, centre ON the deformed surface (the fitted plane's point
// under the footprint centre, lifted by the mean residual of the inliers within 1.5 mm
// in-plane, i.e. the measured table surface there, then moved by the profile's peak
// displacement, +-depth), radius (diameter / 2), depth, profile, outward normal (the fitted
// plane's, toward the sensor); the operator's size range min_size_mm = 0.8 x diameter_min_mm,
// max_size_mm = 1.2 x diameter_max_mm (the drawn range with a fifth of slack either way);
// the viewpoint; noise_sigma_mm = pixel_noise_mm. All in mm, whatever the file's units.
// Deterministic: the same file, options and seed give the same points, bit for bit.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "dingdent/evaluation/ground_truth.h"
#include "dingdent/synth/deformation.h"

namespace dingdent::synth {

struct RealScanInjection {
  std::string file;                // resolved by resolveDataFile (relative: in dataDirectory())
  double unit_scale = 1000.0;      // file units -> mm (1000: the file is in metres)
  int count = 3;                   // defects to place
  double diameter_min_mm = 30.0, diameter_max_mm = 70.0;  // drawn uniformly
  double depth_min_mm = 3.0, depth_max_mm = 6.0;          // drawn uniformly
  double ding_share = 0.5;         // probability of a ding (else a dent)
  std::vector<DeformationProfile> profiles{DeformationProfile::CosineBell, DeformationProfile::Gaussian};
  bool organised = true;           // output width x height with NaNs; false: finite points only
  double min_gap_mm = 10.0;        // between footprints, rim to rim
  // Placement and plane details (see above).
  double plane_threshold_mm = 5.0; // RANSAC and refit inlier distance
  double margin_mm = 10.0;         // well-covered ring around each footprint
  double min_coverage = 0.85;      // share of covered probes over footprint + margin
  double probe_step_mm = 2.0;      // probe raster spacing
  double probe_reach_mm = 1.5;     // a probe is covered by an inlier this close in-plane
  int max_attempts = 4000;         // centre draws per defect before giving up
};

struct InjectedScan {
  std::string source;                   // the resolved file read
  std::vector<Eigen::Vector3f> points;  // mm; organised: width x height in file order, NaN for no data
  std::vector<std::uint32_t> source_index;  // per point, its index in the file (organised: i)
  std::vector<std::uint8_t> displaced;  // per point, 1 when it lies in a footprint and moved
  std::uint32_t width = 0, height = 0;  // organised: the file's; else points.size() x 1
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  // mm: the file's sensor origin
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitZ();  // unit, toward the sensor
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();    // inliers' centroid, mm
  std::size_t plane_inliers = 0;
  double pixel_noise_mm = 0.0;          // sample-to-sample noise (per-block plane fits)
  double ripple_rms_mm = 0.0;           // RMS residual to the one plane: ripple + noise
  std::vector<Deformation> deformations;  // as placed, in the plane's (s, t) coordinates
  evaluation::GroundTruth truth;
};

// Throws dingdent::InputError naming the resolved file when it is missing or unreadable, has
// no finite points or no plane, when the options are out of range, or when the defects cannot
// all be placed.
InjectedScan injectIntoRealScan(const RealScanInjection& options, std::uint64_t seed);

// A PCD through PCL's writer, binary_compressed like the source: organised, width x height
// with NaNs (is_dense false); unorganised, the finite points (dense). In mm, or with
// `metres` every coordinate and the VIEWPOINT / sensor origin divided by 1000 (read it back
// with unit_scale 1000 / --units m). Throws InputError naming the path when it cannot write.
void writeInjectedScan(const InjectedScan& scan, const std::string& path, bool metres);

}  // namespace dingdent::synth
