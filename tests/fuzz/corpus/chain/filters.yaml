# Cleans a raw scan and writes it back: outliers removed, density evened out, oriented
# normals. No detection: report.json lists no deformations.
name: filters-only
pipeline:
  - type: filters.statistical_outlier
    mean_k: 16
    stddev: 3.0
  - type: filters.voxel_grid
  - type: filters.normals
    tag: normals
  - type: writers.ply
    filename: filtered.ply
