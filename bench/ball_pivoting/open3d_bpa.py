"""Open3D's ball pivoting on a PLY cloud with normals: prints seconds and writes the
triangles as int32 triples for bench_ball_pivoting's `analyze`.
usage: open3d_bpa.py CLOUD.ply R1,R2,... TRIANGLES.i32"""
import sys
import time

import numpy as np
import open3d as o3d


def main():
    cloud_path, radii_text, out_path = sys.argv[1:4]
    radii = [float(r) for r in radii_text.split(",")]
    pcd = o3d.io.read_point_cloud(cloud_path)
    if not pcd.has_normals():
        sys.exit("open3d_bpa: the cloud has no normals")
    t0 = time.perf_counter()
    mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_ball_pivoting(pcd, o3d.utility.DoubleVector(radii))
    seconds = time.perf_counter() - t0
    if len(mesh.vertices) != len(pcd.points):
        sys.exit("open3d_bpa: Open3D changed the vertex list; triangles would not match the cloud")
    np.asarray(mesh.triangles, dtype=np.int32).tofile(out_path)
    print(f"seconds={seconds:.4f} points={len(pcd.points)} triangles={len(mesh.triangles)}")


if __name__ == "__main__":
    main()
