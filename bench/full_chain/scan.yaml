# The whole-chain benchmark's scan (bench/full_chain/run.sh makes it; not committed, ~12 MB):
# a raw 1 M-point scan of a curved door-skin area, 560 x 460 mm, at about 0.5 mm spacing, with
# range noise growing at grazing incidence, a rough data edge with mixed pixels, holes, stray
# points, a character line, and a few dents and a ding of the sizes the sweep set uses.
#   dingdent synth bench/full_chain/scan.yaml --output DIR    -> DIR/full_chain_1m.ply
scans:
  - name: full_chain_1m
    description: raw scan, 1 000 000 points, curved panel 560 x 460 mm, 0.5 mm spacing, noise, holes, outliers, 5 dents, 1 ding
    seed: 601
    panel: {shape: cylinder, axis: y, radius_mm: 1500, size_mm: [560, 460], corner_radius_mm: 20, border_roll_mm: 5}
    features:
      - {type: crease, point: [0, -150], direction_deg: 3, height_mm: 2.0, half_width_mm: 14, rounding_mm: 1.0}
    deformations:
      - {type: dent, profile: cosine, position: [-160, 80], diameter_mm: 25, depth_mm: 0.6}
      - {type: dent, profile: hammer, position: [40, 120], diameter_mm: 18, depth_mm: 1.2}
      - {type: dent, profile: gaussian, position: [170, -20], diameter_mm: 35, depth_mm: 0.8}
      - {type: dent, profile: cosine, position: [-60, -40], diameter_mm: 12, depth_mm: 0.5}
      - {type: dent, profile: cosine, position: [120, 150], diameter_mm: 30, depth_mm: 1.0, ellipticity: 0.5, orientation_deg: 30}
      - {type: ding, profile: cosine, position: [-200, -60], diameter_mm: 16, depth_mm: 0.6}
    scanner:
      viewpoint: [80, -150, 900]
      look_at: [0, 0, 0]
      spacing_mm: 0.5
      target_points: 1000000
      noise_sigma_mm: 0.05
      noise_incidence_gain: 0.5
      holes: {count: 6, radius_mm: [3, 10]}
      border: {roughness_mm: 2, band_mm: 4, sigma_mm: 0.2, mixed_pixel_fraction: 0.05, mixed_pixel_mm: 3}
      outliers: {count: 200, distance_mm: [3, 30]}
    operator: {min_size_mm: 5, max_size_mm: 50}
