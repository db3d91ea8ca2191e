# Threshold sensitivity (chapter Figures 15-16): the metric sigma against s, the threshold bin
# moved 50 and 25 bins below and above the automatic one (read from each scan's own base run).
name: threshold_sensitivity
description: >-
  analysis.octree's threshold as a fixed bin, offset from the bin the auto threshold chose on the same scan
  (-50 .. +50), for metric s (the chapter's) and sigma (the node alone).
chains:
  - name: s
    set: [analysis.octree.metric=s]
    remove: [analysis.residual]
  - name: sigma
    set: [analysis.octree.metric=sigma]
    remove: [analysis.residual]
scan_sets:
  - {name: casing, path: "../../build/scans/chapter/casing_panel_*"}
  - {name: artificial, path: "../../build/scans/chapter/artificial_*"}
sweeps:
  - name: bin_offset
    parameter: analysis.octree.threshold_bin
    values: [-50, -25, 0, 25, 50]
    offset_from: "analysis.octree:threshold.bin"
    clamp: [1, 257]
    set: [analysis.octree.threshold=bin]
plot: {x_label: "threshold bin - auto bin"}
