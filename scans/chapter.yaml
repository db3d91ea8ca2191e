# The chapter's data sets (Yogeswaran & Payeur 2012, section 3.3 and Table 1), rebuilt:
# the originals are not public. See docs/scans.md for what each contains and why it is hard.
# Make them with:  dingdent synth scans/chapter.yaml --output scans/chapter
scans:
  # --- Computer casing panel: 200 x 150 mm sheet, 3 hammered dents ~20 mm wide, 2.5 mm deep.
  - name: casing_panel_14626
    description: hammered casing panel, 14 626 points, noisy, holes on the borders
    seed: 101
    panel: {shape: flat, size_mm: [200, 150], corner_radius_mm: 3, border_roll_mm: 3}
    deformations: &casing_dents
      - {type: dent, profile: hammer, position: [-52, 24], diameter_mm: 21, depth_mm: 2.5, ellipticity: 0.9, orientation_deg: 20}
      - {type: dent, profile: hammer, position: [18, -32], diameter_mm: 19, depth_mm: 2.4, ellipticity: 0.85, orientation_deg: -35}
      - {type: dent, profile: hammer, position: [58, 36], diameter_mm: 20, depth_mm: 2.6}
    scanner: &casing_scanner
      viewpoint: [40, -90, 480]
      look_at: [0, 0, 0]
      spacing_mm: 1.4
      target_points: 14626
      noise_sigma_mm: 0.12
      noise_incidence_gain: 0.6
      holes: {count: 7, radius_mm: [4, 11], on_border: true}
      border: {roughness_mm: 2.5, band_mm: 5, sigma_mm: 0.35, mixed_pixel_fraction: 0.1, mixed_pixel_mm: 4}
      outliers: {count: 12, distance_mm: [3, 25]}
      ripple: {amplitude_mm: 0.04, wavelength_mm: 30, direction_deg: 15}
    operator: {min_size_mm: 10, max_size_mm: 40}

  - name: casing_panel_3647
    description: the same panel scanned coarsely, 3 647 points
    seed: 102
    panel: {shape: flat, size_mm: [200, 150], corner_radius_mm: 3, border_roll_mm: 3}
    deformations: *casing_dents
    scanner:
      <<: *casing_scanner
      spacing_mm: 2.8
      target_points: 3647
    operator: {min_size_mm: 10, max_size_mm: 40}

  - name: casing_panel_smoothed
    description: the 14 626-point scan without its stray points, meshed along its ray grid and Laplacian-smoothed (the chapter's filtered copy)
    seed: 101
    panel: {shape: flat, size_mm: [200, 150], corner_radius_mm: 3, border_roll_mm: 3}
    deformations: *casing_dents
    # A filtered copy is filtered before it is smoothed: smoothing a stray point into the surface
    # makes a bump of a deformation's shape that no later test can tell from one (docs/scans.md).
    scanner: {<<: *casing_scanner, outliers: {count: 0}}
    smoothing: {iterations: 4, lambda: 0.5}
    output: {format: ply}
    operator: {min_size_mm: 10, max_size_mm: 40}

  # --- Mock car door: ~700 x 780 mm, curved, a door handle, a window frame step, a character
  # line; 3 paper dings ~10 mm wide and 10 mm high; heavy noise and rough borders.
  - name: car_door_32202
    description: mock car door, 32 202 points, heavy noise, rough borders
    seed: 201
    panel: &door_panel {shape: cylinder, axis: y, radius_mm: 1500, size_mm: [700, 780], corner_radius_mm: 40, border_roll_mm: 8}
    features: &door_features
      - {type: step, point: [0, 250], direction_deg: 0, height_mm: 22, width_mm: 8}        # window frame
      - {type: fold, point: [0, -110], direction_deg: 2, angle_deg: 7, rounding_mm: 3}     # character line
      - {type: handle, center: [170, 90], orientation_deg: 0, pocket_mm: [190, 60], pocket_depth_mm: 18,
         corner_radius_mm: 22, wall_mm: 6, grip_mm: [160, 26], grip_offset_mm: [0, 10], grip_height_mm: 9}
    deformations: &door_dings
      - {type: ding, profile: cosine, position: [-190, 60], diameter_mm: 10, depth_mm: 10}
      - {type: ding, profile: cosine, position: [-60, -250], diameter_mm: 11, depth_mm: 9.5}
      - {type: ding, profile: cosine, position: [150, -200], diameter_mm: 10, depth_mm: 10.5}
    scanner: &door_scanner
      viewpoint: [-150, -200, 1600]
      look_at: [0, 0, 0]
      spacing_mm: 4.0
      target_points: 32202
      noise_sigma_mm: 0.45
      noise_incidence_gain: 1.0
      holes: {count: 8, radius_mm: [6, 18]}
      border: {roughness_mm: 9, band_mm: 16, sigma_mm: 1.5, dropout: 0.4, mixed_pixel_fraction: 0.2, mixed_pixel_mm: 12}
      outliers: {count: 60, distance_mm: [5, 60]}
      density_patches: {count: 3, radius_mm: [60, 120], keep_fraction: 0.55}
      ripple: {amplitude_mm: 0.25, wavelength_mm: 80, direction_deg: 30}
    operator: {min_size_mm: 5, max_size_mm: 30}

  - name: car_door_smoothed
    description: the door scan without its stray points, meshed along its ray grid and Taubin-smoothed once (the chapter's filtered copy)
    seed: 201
    panel: *door_panel
    features: *door_features
    deformations: *door_dings
    scanner: {<<: *door_scanner, outliers: {count: 0}}
    # The chapter's filtered door lowers the noise "further separating [its peaks] from the
    # deformation peaks": at 4 mm spacing one Taubin step takes ~40% off the sample-to-sample
    # noise and ~25% off a 10 mm ding; five plain Laplacian steps took 85% off the dings.
    smoothing: {iterations: 1, lambda: 0.5, mu: -0.53}
    output: {format: ply}
    operator: {min_size_mm: 5, max_size_mm: 30}

  # --- Artificial meshes: exact samples of the height field, no noise.
  - name: artificial_flat_small_dent
    description: flat 100 x 100 mm, one 12 mm dent 1 mm deep
    sampling: exact
    exact: {spacing_mm: 1.0, viewpoint: [0, 0, 500]}
    panel: {shape: flat, size_mm: [100, 100]}
    deformations: [{type: dent, profile: cosine, position: [8, -5], diameter_mm: 12, depth_mm: 1.0}]
    output: {format: ply, mesh: true}
    operator: {min_size_mm: 5, max_size_mm: 25}

  - name: artificial_flat_large_ding
    description: flat 100 x 100 mm, one 40 mm ding 4 mm high
    sampling: exact
    exact: {spacing_mm: 1.0, viewpoint: [0, 0, 500]}
    panel: {shape: flat, size_mm: [100, 100]}
    deformations: [{type: ding, profile: cosine, position: [-6, 4], diameter_mm: 40, depth_mm: 4.0}]
    output: {format: ply, mesh: true}
    operator: {min_size_mm: 20, max_size_mm: 60}

  - name: artificial_curved_small_dent
    description: cylinder (radius 200 mm) 100 x 100 mm, one 12 mm dent 1 mm deep off the crown
    sampling: exact
    exact: {spacing_mm: 1.0, viewpoint: [0, 0, 500]}
    panel: {shape: cylinder, axis: y, radius_mm: 200, size_mm: [100, 100]}
    deformations: [{type: dent, profile: cosine, position: [22, 10], diameter_mm: 12, depth_mm: 1.0}]
    output: {format: ply, mesh: true}
    operator: {min_size_mm: 5, max_size_mm: 25}

  - name: artificial_curved_large_ding
    description: cylinder (radius 200 mm) 100 x 100 mm, one 40 mm ding 4 mm high
    sampling: exact
    exact: {spacing_mm: 1.0, viewpoint: [0, 0, 500]}
    panel: {shape: cylinder, axis: y, radius_mm: 200, size_mm: [100, 100]}
    deformations: [{type: ding, profile: cosine, position: [-15, -8], diameter_mm: 40, depth_mm: 4.0}]
    output: {format: ply, mesh: true}
    operator: {min_size_mm: 20, max_size_mm: 60}
