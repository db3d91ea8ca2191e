# Recall against the depth / noise ratio: the sweep set's 25 mm x 0.5 mm cosine dent at noise
# sigma 0.02-0.2 mm (two spacings each), for our chain and the two baselines.
# Scans: build/scans/sweep (scripts/results, or dingdent synth scans/sweep.yaml --output build/scans/sweep).
name: noise_sweep
description: >-
  One 25 mm x 0.5 mm dent at four noise levels (sigma 0.02, 0.05, 0.1, 0.2 mm: depth / noise 25, 10, 5, 2.5),
  at 0.8 and 1.6 mm spacing; the default chain against the baselines.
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
  - {name: depth_noise_25, path: "../../build/scans/sweep/sweep_dent25_n0p02_*", x: 25}
  - {name: depth_noise_10, path: "../../build/scans/sweep/sweep_dent25_n0p05_*", x: 10}
  - {name: depth_noise_5, path: "../../build/scans/sweep/sweep_dent25_n0p1_*", x: 5}
  - {name: depth_noise_2.5, path: "../../build/scans/sweep/sweep_dent25_n0p2_*", x: 2.5}
plot: {x_label: "dent depth / noise sigma"}
