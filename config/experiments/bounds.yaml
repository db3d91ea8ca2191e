# What classification.bounds removes: every classified segment, against those it keeps by the
# certainty model's probability (the default) and by the hand-set shape bounds it replaced.
name: bounds
description: >-
  Segments before classification.bounds (the chain without it: every classified segment is a detection) and
  after it (the default chain: size bounds, then probability >= 0.5) and after the hand-set shape bounds
  (decision: bounds), on the car door scans and on the other chapter scans.
chains:
  - name: before_bounds
    remove: [classification.bounds]
  - name: after_bounds
  - name: hand_set_bounds
    set: [classification.bounds.decision=bounds]
scan_sets:
  - {name: car_door, path: "../../build/scans/chapter/car_door_*"}
  - {name: other_chapter, path: ["../../build/scans/chapter/casing_panel_*", "../../build/scans/chapter/artificial_*"]}
