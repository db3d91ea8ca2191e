# The chapter's Table 1 on the rebuilt chapter sets: its point-count certainty against our
# weighted one, everything else the default chain. Scans: scripts/results generates them into
# build/scans/chapter (or: dingdent synth scans/chapter.yaml --output build/scans/chapter).
name: table1
description: >-
  The chapter's Table 1 on the rebuilt sets: classification.point_count (the chapter's plane and majority
  fraction) against classification.weighted (ours: quadric reference, noise band, area x height weights),
  the rest of the chain the default.
chains:
  - name: point_count
    replace: {classification.weighted: classification.point_count}
  - name: weighted
scan_sets:
  - {name: chapter, path: ../../build/scans/chapter}
notes: |
  The chapter's numbers (ALGORITHM.md section 5, Table 1, point-count certainty of each deformation; 9 of 10
  types right):

  | scan family | chapter's certainty per deformation |
  |---|---|
  | car door (3 dings) | 0.636, 0.644, 0.609 |
  | casing panel (3 dents) | 0.502 (misread as a ding), 0.511, 0.546 |
  | artificial flat small dent / large ding | 0.583 / 0.896 |
  | artificial curved small dent / large ding | 0.667 / 0.558 |

  Ours are in the per-scan table, column "certainty per truth" ("-": that truth was not found).
