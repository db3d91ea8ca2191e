#pragma once
// Conversions between dingdent's TriangleMesh and PCL's PolygonMesh (which carries its
// vertices in a PCLPointCloud2 blob). Heavy PCL headers stay in the .cpp.
#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"

namespace pcl {
struct PolygonMesh;
}

namespace dingdent::geometry {

// Triangulates polygons with more than three corners as fans. Throws std::out_of_range
// when a face index is outside the vertex list.
TriangleMesh fromPolygonMesh(const pcl::PolygonMesh& polygon_mesh);

// Writes x y z (and normal_x.. when the mesh has vertex normals).
void toPolygonMesh(const TriangleMesh& mesh, pcl::PolygonMesh& polygon_mesh);

// A mesh whose vertices are the cloud's points (and normals, when has_normals).
TriangleMesh meshVerticesFromCloud(const Cloud& cloud, bool has_normals);

// The mesh's vertices (and normals) as a cloud.
CloudPtr cloudFromMeshVertices(const TriangleMesh& mesh);

// Per-vertex normals as the area-weighted mean of incident face normals (unit length;
// isolated vertices get (0,0,0)).
void computeVertexNormalsFromFaces(TriangleMesh& mesh);

}  // namespace dingdent::geometry
