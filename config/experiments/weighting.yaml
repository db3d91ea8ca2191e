# Uniform against area weighting across analysis levels (chapter Figure 12).
name: weighting
description: >-
  analysis.octree's variant: triangle_area (the chapter's), triangle_uniform (equal weights) and point_uniform
  (vertex normals, Woo et al. 2002), each at analysis levels 3-7 (segmentation one level coarser).
chains:
  - name: triangle_area
    set: [analysis.octree.variant=triangle_area]
    remove: [analysis.residual]
  - name: triangle_uniform
    set: [analysis.octree.variant=triangle_uniform]
    remove: [analysis.residual]
  - name: point_uniform
    set: [analysis.octree.variant=point_uniform]
    remove: [analysis.residual]
scan_sets:
  - {name: chapter, path: ../../build/scans/chapter}
sweeps:
  - parameter: analysis.octree.level
    range: [3, 7]
plot: {x_label: "analysis level"}
