# Our chain against what a PCL user would write and against a residual (surface-defect) map,
# all three ending in the same classification.weighted and classification.bounds.
name: baselines
description: >-
  analysis.octree + segmentation.blobs (ours) against analysis.curvature (PCL surface variation, robust
  threshold, Euclidean clusters) and analysis.residual (distance to a robust local quadric over a neighbourhood
  larger than the largest deformation, threshold at k robust sigmas); the same filters, mesh, classification
  and bounds for all three.
chains:
  - name: octree
  - name: curvature
    replace: {analysis.octree: analysis.curvature}
    remove: [segmentation.blobs]
  - name: residual
    replace: {analysis.octree: analysis.residual}
    remove: [segmentation.blobs]
scan_sets:
  - {name: chapter, path: ../../build/scans/chapter}
  - {name: sweep, path: ../../build/scans/sweep}
