# Our chain against what a PCL user would write and against a residual (surface-defect) map,
# all three ending in the same classification.weighted and classification.bounds.
name: baselines
description: >-
  The default chain (analysis.octree + segmentation.blobs with analysis.residual added as a second detector),
  the octree alone (the chapter's detector, ours), analysis.curvature (PCL surface variation, robust
  threshold, Euclidean clusters) and analysis.residual (distance to a robust local quadric over a neighbourhood
  larger than the largest deformation, threshold at k robust sigmas) alone; the same filters, mesh,
  classification and bounds for all four.
chains:
  - name: default
  - name: octree
    remove: [analysis.residual]
  - name: curvature
    replace: {analysis.octree: analysis.curvature}
    remove: [segmentation.blobs, analysis.residual]
  - name: residual
    remove: [analysis.octree, segmentation.blobs]
scan_sets:
  - {name: chapter, path: ../../build/scans/chapter}
  - {name: sweep, path: ../../build/scans/sweep}
