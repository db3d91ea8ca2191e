# The built-in default chain (compiled into dingdent; `dingdent run` uses it without --config).
# Only the operator's size range (--min-size, --max-size) should change between scans; every
# scale below is derived from it or from the measured point spacing.
name: default
description: raw scan to deformation report
pipeline:
  - type: filters.statistical_outlier
    mean_k: 16
    stddev: 3.0
  - type: filters.normals
  - type: writers.ply
    filename: processed.ply
