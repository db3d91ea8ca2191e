# The built-in default chain (compiled into dingdent; `dingdent run` uses it without --config).
# Only the operator's size range (--min-size, --max-size) should change between scans: every
# scale below is derived from it or from the measured point spacing (see docs/stages.md).
name: default
description: raw scan to the marking robot's list of dings and dents
pipeline:
  - type: filters.statistical_outlier     # stray points and mixed pixels
  - type: filters.voxel_grid              # even density; leaf min-size/10, at least the spacing
  - type: filters.panel                   # the panel alone: no wall, neighbour or table objects
  - type: filters.normals                 # oriented toward the scanner: the panel's outside
  - type: surface.ball_pivoting           # radii 1.5x and 3x the mean spacing
  - type: surface.laplacian               # Taubin: noise down, panel and deformations kept
    iterations: 5
  - type: surface.ripple                  # a scanner's ripple (one plane wave) out of the mesh
  - type: analysis.octree                 # area-weighted normal spread, s over L-1..L+1, auto threshold
  - type: segmentation.blobs              # 26-connected feature voxels
  - type: analysis.residual               # second detector: distance from a robust local quadric,
    add: true                             # for dents too shallow to spread the normals
  - type: classification.weighted         # ding/dent against the plane around each segment
  - type: classification.bounds           # sizes from the operator's range; the rest "rejected"
  - type: writers.ply                     # the mesh with per-vertex s and segment ids
    filename: mesh.ply
