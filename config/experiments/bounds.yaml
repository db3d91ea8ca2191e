# What classification.bounds removes: every classified segment against those within the
# operator's size range and the depth, area, compactness and surround bounds.
name: bounds
description: >-
  Segments before classification.bounds (the chain without it: every classified segment is a detection) and
  after it (the default chain), on the car door scans and on the other chapter scans.
chains:
  - name: before_bounds
    remove: [classification.bounds]
  - name: after_bounds
scan_sets:
  - {name: car_door, path: "../../build/scans/chapter/car_door_*"}
  - {name: other_chapter, path: ["../../build/scans/chapter/casing_panel_*", "../../build/scans/chapter/artificial_*"]}
