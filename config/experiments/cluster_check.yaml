# A small experiment for the cluster paths (scripts/slurm-check, docs/deployment.md): the four
# committed artificial scans under two values of the analysis cell fraction, 8 runs of about a
# second each, so that 4 shards and their merge can be compared with one unsharded run.
name: cluster_check
description: >-
  The four committed artificial scans (flat and curved, a large ding and a small dent) with the
  default chain at two analysis cell fractions.
chains:
  - name: default
scan_sets:
  - {name: artificial, path: "../../scans/chapter/artificial_*"}
sweeps:
  - {parameter: analysis.octree.cell_fraction, values: [1.0, 0.8]}
