#pragma once
// Baseline 2, a surface-defect map: the distance of every vertex from a smooth reference
// surface, a local quadric z = q(x, y) fitted (in the neighbourhood's PCA frame) over a
// radius larger than the largest expected deformation, refitted twice without the points
// beyond 2.5 robust sigmas so a deformation does not pull its own reference; a robust noise
// estimate (1.4826 MAD of the residuals: by default the smaller of each fit's own disc's and
// that of the residuals just around the vertex, its cell and the 26 next to it, which a design
// line elsewhere in the disc does not raise; kept between a quarter of the whole mesh's and
// the whole mesh's; of the whole mesh with setLocalNoise(false)), vertices beyond k sigma
// flagged, per sign (they
// become segments in segmentation/vertex_clusters.h, Euclidean clusters per sign, as the
// analysis.residual stage does). The approach of Doring et al. 2004 and of commercial
// surface-defect maps. Quadrics are fitted at the centres of a grid of cells (fit radius / 4)
// and each vertex measured against its cell's quadric.
//
// Adaptive windows (setAdaptiveWindows, analysis.residual adaptive_windows; off by default): a
// disc that a design line, a step or a recess crosses keeps its larger side and leaves the
// other out, so the cells on the smaller side are measured against the wrong surface and
// flagged as a band along the feature, which swallows the dents beside it. With adaptive
// windows each cell is measured against the best-fitting of the discs centred within half the
// fit radius of it (all of which cover it): the least robust scatter over the share of points
// kept, the own disc left only for one 1.5 x better (the least of a dozen similar scatters is
// lower by chance alone). The choice of neighbourhood by its fit, as robust normal estimators
// pick the neighbourhood on one side of a sharp edge; no more fits, the neighbours' quadrics
// being the grid's own. On the corpus (docs/results-notes.md, session 13): train 122 -> 126
// found at 9 false, a second draw of train's distributions 202 -> 206 at 26, but the test
// split 87 -> 87 found at 12 -> 23 false (one scene's row of six recessed emblems: five pieces
// between them, reported at 0.54-0.96), so it stays off until such pieces are told apart.
//
// Two scales (setFineScale): a quadric over the whole fit radius cannot follow a design line, a
// handle's recess or a ripple crest inside its disc, and the band of misfit it leaves joins the
// dents beside it into one region too wide to be a deformation. A second reference over a
// fraction of the radius is fitted too, and a vertex is measured against it where the large
// one's robust scatter is more than twice the small one's (there the large one does not follow
// the panel); elsewhere the large one stays, since a deformation as wide as --max-size is left
// out of its fit but pulls a small one toward itself. Off by default (analysis.residual
// fine_scale: 0): on the corpus's train split 0.5 took recall from 0.580 to 0.608 at precision
// 0.840 -> 0.833, but it reported a design line of the real Ferrari door as a deformation, and
// the chain must not (docs/results-notes.md, "A second reference scale").
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::analysis {

struct ResidualStats {
  double fit_radius_mm = 0.0;
  std::size_t fits = 0;
  double noise_sigma_mm = 0.0, threshold_mm = 0.0;  // of the whole mesh
  double local_sigma_median_mm = 0.0;               // the median of the neighbourhoods' sigmas
  std::size_t flagged = 0;
  std::size_t fine_vertices = 0;  // measured against the finer reference (setFineScale)
  std::size_t cells = 0, cells_on_neighbour_disc = 0;  // adaptive windows: cells measured against another's disc
};

class ResidualDetector {
public:
  void setInputMesh(const geometry::TriangleMesh::ConstPtr& mesh) { mesh_ = mesh; }
  void setFitRadius(double mm) { fit_radius_mm_ = mm; }
  void setThresholdSigmas(double k) { k_ = k; }
  void setMinDepth(double mm) { min_depth_mm_ = mm; }           // flagged only if also this deep
  void setMaxFitPoints(std::size_t points) { max_fit_points_ = points; }
  // Each vertex judged by the noise of its own fit's neighbourhood (true, the default) or by
  // the whole mesh's.
  void setLocalNoise(bool local) { local_noise_ = local; }
  // With local noise: a vertex's sigma is the smaller of its fit disc's and the scatter of the
  // residuals just around it (its cell and the 26 next to it, 0.75 fit radius across; true,
  // the default), or its fit disc's alone (false).
  void setNearNoise(bool near) { near_noise_ = near; }
  // A second reference fitted over fine_scale x the fit radius (0: none): a vertex is measured
  // against it where the large one scatters more than kFineMisfitRatio times as much.
  void setFineScale(double fine_scale) { fine_scale_ = fine_scale; }
  static constexpr double kFineMisfitRatio = 2.0;
  // Adaptive windows (off by default): each cell measured
  // against the best-fitting of the discs centred within half the fit radius of it, not only
  // its own: beside a design line or a step, a disc on the cell's own side of it.
  void setAdaptiveWindows(bool on) { adaptive_windows_ = on; }

  // The flagged vertices, ascending: above (outward of the reference) and below it.
  void compute(std::vector<std::uint32_t>& above, std::vector<std::uint32_t>& below);
  const ResidualStats& stats() const { return stats_; }
  // Signed residual per vertex (along the local reference's outward normal), after compute().
  const std::vector<double>& residuals() const { return residuals_; }

private:
  struct ScaleFit {
    std::vector<double> residual, sigma;  // per vertex; NaN where no fit reached
    std::vector<double> near_sigma;       // per vertex, its cell's and neighbours' scatter (nearScatter)
    std::size_t fits = 0, cells = 0, cells_on_neighbour_disc = 0;
  };
  ScaleFit fitAtRadius(const std::vector<Eigen::Vector3f>& normal, double radius) const;
  std::size_t preferFineWhereCoarseMisfits(ScaleFit& coarse, const ScaleFit& fine) const;
  void flagVertices(std::vector<std::uint32_t>& above, std::vector<std::uint32_t>& below);
  geometry::TriangleMesh::ConstPtr mesh_;
  double fit_radius_mm_ = 50.0;
  double k_ = 4.0;
  double min_depth_mm_ = 0.0;
  std::size_t max_fit_points_ = 600;
  ResidualStats stats_;
  bool local_noise_ = true;
  bool near_noise_ = true;
  double fine_scale_ = 0.0;
  bool adaptive_windows_ = false;
  std::vector<double> residuals_;
  std::vector<double> local_sigma_;  // per vertex, its fit's sigma
};

}  // namespace dingdent::analysis
