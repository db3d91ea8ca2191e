#pragma once
// Laplacian mesh smoothing for noisy scans (the chapter smooths its noisiest meshes this way
// before the analysis), with Taubin's lambda/mu variant (Taubin 1995, "A signal processing
// approach to fair surface design") so the panel does not shrink, fixed border vertices so it
// does not pull in from its edges, and an optional cap on how far a vertex may move so a
// deformation (millimetres deep) survives while the noise (tenths) is smoothed away.
//
// Umbrella operator: every vertex moves toward the mean of its edge neighbours,
// p <- p + w (mean - p), all vertices at once (Jacobi), so the result does not depend on the
// thread count. Laplacian: w = lambda every iteration. Taubin: a lambda step then a mu step
// (mu < -lambda < 0) per iteration. Vertex normals are recomputed from the smoothed faces.
#include <memory>
#include <utility>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::geometry {
struct VertexAdjacency;
}

namespace dingdent::surface {

class LaplacianSmoothing {
public:
  using Ptr = std::shared_ptr<LaplacianSmoothing>;
  enum class Method { Laplacian, Taubin };

  void setInputMesh(const geometry::TriangleMesh::ConstPtr& mesh) { mesh_ = mesh; }
  const geometry::TriangleMesh::ConstPtr& getInputMesh() const { return mesh_; }

  void setMethod(Method method) { method_ = method; }
  Method getMethod() const { return method_; }
  void setIterations(int iterations) { iterations_ = iterations; }
  int getIterations() const { return iterations_; }
  // Step factor toward the neighbours' mean, in (0, 1].
  void setLambda(double lambda) { lambda_ = lambda; }
  double getLambda() const { return lambda_; }
  // Taubin's inflating step, negative with |mu| > lambda (default -0.53 with lambda 0.5).
  void setMu(double mu) { mu_ = mu; }
  double getMu() const { return mu_; }
  // Vertices on a boundary edge stay where they are.
  void setKeepBoundary(bool keep) { keep_boundary_ = keep; }
  bool getKeepBoundary() const { return keep_boundary_; }
  // No vertex ends farther than this (mm) from where it started; 0 = no limit.
  void setMaxDisplacement(double mm) { max_displacement_ = mm; }
  double getMaxDisplacement() const { return max_displacement_; }
  // 0 = dingdent::threadCount()'s default (dingdent/common/parallel.h).
  void setNumberOfThreads(unsigned threads) { threads_ = threads; }
  // The input mesh's vertex adjacency (geometry::buildVertexAdjacency of its triangles), when
  // the caller has it already; otherwise compute() builds it.
  void setAdjacency(std::shared_ptr<const geometry::VertexAdjacency> adjacency) { adjacency_ = std::move(adjacency); }

  // Throws dingdent::InputError for a missing mesh or parameters out of range.
  void compute(geometry::TriangleMesh& output);

private:
  geometry::TriangleMesh::ConstPtr mesh_;
  Method method_ = Method::Taubin;
  int iterations_ = 10;
  double lambda_ = 0.5;
  double mu_ = -0.53;
  bool keep_boundary_ = true;
  double max_displacement_ = 0.0;
  unsigned threads_ = 0;
  std::shared_ptr<const geometry::VertexAdjacency> adjacency_;
};

}  // namespace dingdent::surface
