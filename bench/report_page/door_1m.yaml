# A 1 M-point scan for measuring report.html's size (docs/inspection.md, "The 3D view"):
# a flat 900 x 700 mm panel at 0.7 mm spacing with three deformations.
scans:
  - name: door_1m
    seed: 11
    panel: {shape: flat, size_mm: [900, 700], corner_radius_mm: 3, border_roll_mm: 3}
    deformations:
      - {type: dent, profile: hammer, position: [-200, 100], diameter_mm: 30, depth_mm: 1.5}
      - {type: ding, profile: hammer, position: [150, -120], diameter_mm: 25, depth_mm: 1.2}
      - {type: dent, profile: hammer, position: [250, 200], diameter_mm: 20, depth_mm: 1.0}
    scanner: {viewpoint: [0, -300, 1500], look_at: [0, 0, 0], spacing_mm: 0.7, target_points: 1000000, noise_sigma_mm: 0.05}
    operator: {min_size_mm: 10, max_size_mm: 50}
