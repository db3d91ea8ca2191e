# Sweep set: realistic automotive dents (10-40 mm wide, 0.2-3 mm deep) on curved panels,
# across noise levels and densities, next to design features and the border, close pairs,
# elliptical ones, and clean panels (every detection on those is a false alarm).
# Make them with:  dingdent synth scans/sweep.yaml --output scans/sweep   (not committed: ~15 MB)
defaults:
  seed: 301
  panel: {shape: cylinder, axis: y, radius_mm: 1200, size_mm: [260, 200], corner_radius_mm: 10, border_roll_mm: 4}
  scanner:
    viewpoint: [60, -120, 650]
    look_at: [0, 0, 0]
    spacing_mm: 1.0
    noise_sigma_mm: 0.05
    noise_incidence_gain: 0.5
    holes: {count: 2, radius_mm: [3, 8]}
    border: {roughness_mm: 2, band_mm: 4, sigma_mm: 0.2, mixed_pixel_fraction: 0.05, mixed_pixel_mm: 3}
    outliers: {count: 10, distance_mm: [3, 30]}
  operator: {min_size_mm: 8, max_size_mm: 50}

scans:
  # Noise x density: one 25 mm dent, 0.5 mm deep (a shallow, typical dent).
  - name: sweep_dent25
    description: 25 mm dent, 0.5 mm deep, noise and density swept
    deformations: [{type: dent, profile: cosine, position: [35, 20], diameter_mm: 25, depth_mm: 0.5}]
    vary:
      - {key: scanner.noise_sigma_mm, label: n, values: [0.02, 0.05, 0.1, 0.2]}
      - {key: scanner.spacing_mm, label: sp, values: [0.8, 1.6]}

  # Size x depth at moderate noise: from barely visible to obvious.
  - name: sweep_size
    description: one dent, diameter and depth swept, noise 0.05 mm
    deformations: [{type: dent, profile: hammer, position: [-30, 15], diameter_mm: 25, depth_mm: 1.0}]
    vary:
      - key: deformations
        names: [10x0p2, 10x1, 20x0p2, 20x3, 40x0p2, 40x1, 40x3]
        values: [
          [{type: dent, profile: hammer, position: [-30, 15], diameter_mm: 10, depth_mm: 0.2}],
          [{type: dent, profile: hammer, position: [-30, 15], diameter_mm: 10, depth_mm: 1.0}],
          [{type: dent, profile: hammer, position: [-30, 15], diameter_mm: 20, depth_mm: 0.2}],
          [{type: dent, profile: hammer, position: [-30, 15], diameter_mm: 20, depth_mm: 3.0}],
          [{type: dent, profile: hammer, position: [-30, 15], diameter_mm: 40, depth_mm: 0.2}],
          [{type: dent, profile: hammer, position: [-30, 15], diameter_mm: 40, depth_mm: 1.0}],
          [{type: dent, profile: hammer, position: [-30, 15], diameter_mm: 40, depth_mm: 3.0}]]

  - name: near_character_line
    description: 20 mm dent 0.8 mm deep, its rim 4 mm from a sharp character line (ridge), plus a fold
    features:
      - {type: crease, point: [0, 0], direction_deg: 5, height_mm: 2.5, half_width_mm: 12, rounding_mm: 0.8}
      - {type: fold, point: [0, -70], direction_deg: 0, angle_deg: 6, rounding_mm: 2}
    deformations: [{type: dent, profile: cosine, position: [40, 28], diameter_mm: 20, depth_mm: 0.8}]

  - name: near_handle
    description: 18 mm dent 0.6 mm deep beside a door handle pocket and grip; ding 30 mm on the far side
    panel: {shape: cylinder, axis: y, radius_mm: 1200, size_mm: [300, 220], corner_radius_mm: 10, border_roll_mm: 4}
    features:
      - {type: handle, center: [-20, 10], pocket_mm: [170, 55], pocket_depth_mm: 16, corner_radius_mm: 20,
         wall_mm: 5, grip_mm: [140, 24], grip_offset_mm: [0, 8], grip_height_mm: 8}
    deformations:
      - {type: dent, profile: cosine, position: [-20, -38], diameter_mm: 18, depth_mm: 0.6}
      - {type: ding, profile: gaussian, position: [100, 70], diameter_mm: 30, depth_mm: 0.7}

  - name: near_emblem_and_frame
    description: dent next to an emblem recess and a window frame step
    features:
      - {type: emblem, center: [-50, -30], size_mm: [60, 24], depth_mm: 1.2, corner_radius_mm: 12, wall_mm: 1.5}
      - {type: step, point: [0, 60], direction_deg: 0, height_mm: 15, width_mm: 5}
    deformations:
      - {type: dent, profile: cosine, position: [2, -30], diameter_mm: 22, depth_mm: 0.7}
      - {type: dent, profile: hammer, position: [60, 35], diameter_mm: 16, depth_mm: 1.2}

  - name: near_border_and_cutout
    description: dents 12 mm from the panel edge and beside a cut-out
    features:
      - {type: cutout, center: [50, -20], size_mm: [40, 40], corner_radius_mm: 20}
    deformations:
      - {type: dent, profile: cosine, position: [-110, 40], diameter_mm: 16, depth_mm: 0.8}
      - {type: dent, profile: cosine, position: [50, 18], diameter_mm: 20, depth_mm: 1.0}
      - {type: ding, profile: cosine, position: [0, -84], diameter_mm: 18, depth_mm: 0.6}

  - name: close_pair
    description: two 20 mm dents with centres 14 mm apart (closer than one diameter), and a ding 24 mm from a dent
    deformations:
      - {type: dent, profile: cosine, position: [-40, 0], diameter_mm: 20, depth_mm: 1.0}
      - {type: dent, profile: cosine, position: [-26, 0], diameter_mm: 20, depth_mm: 0.8}
      - {type: dent, profile: cosine, position: [50, 40], diameter_mm: 22, depth_mm: 1.0}
      - {type: ding, profile: cosine, position: [50, 16], diameter_mm: 16, depth_mm: 0.7}

  - name: elliptical
    description: elongated dents (ellipticity 0.3-0.5) at several orientations and a long crease-like ding
    deformations:
      - {type: dent, profile: cosine, position: [-60, 30], diameter_mm: 40, depth_mm: 1.0, ellipticity: 0.3, orientation_deg: 30}
      - {type: dent, profile: gaussian, position: [40, -40], diameter_mm: 30, depth_mm: 0.8, ellipticity: 0.5, orientation_deg: -70}
      - {type: ding, profile: cosine, position: [60, 50], diameter_mm: 36, depth_mm: 0.5, ellipticity: 0.35, orientation_deg: 90}

  - name: saddle_mixed
    description: saddle-shaped panel with a ding and dents of all three profiles, heavier noise and ripple
    panel: {shape: saddle, radii_mm: [900, 1400], size_mm: [260, 200], corner_radius_mm: 10, border_roll_mm: 4}
    scanner:
      noise_sigma_mm: 0.12
      ripple: {amplitude_mm: 0.05, wavelength_mm: 25, direction_deg: 40}
    deformations:
      - {type: dent, profile: hammer, position: [-70, -40], diameter_mm: 24, depth_mm: 1.5}
      - {type: dent, profile: gaussian, position: [20, 45], diameter_mm: 30, depth_mm: 0.6}
      - {type: ding, profile: cosine, position: [75, -35], diameter_mm: 15, depth_mm: 0.5}

  - name: sphere_uneven_density
    description: sphere-cap panel seen obliquely with sparse patches (uneven density, the chapter's Figure 11)
    panel: {shape: sphere, radius_mm: 900, size_mm: [260, 200], corner_radius_mm: 10}
    scanner:
      viewpoint: [-250, -150, 550]
      density_patches: {count: 4, radius_mm: [25, 45], keep_fraction: 0.35}
    deformations:
      - {type: dent, profile: cosine, position: [-40, 10], diameter_mm: 26, depth_mm: 0.8}
      - {type: dent, profile: cosine, position: [70, -30], diameter_mm: 18, depth_mm: 0.5}

  - name: posed_panel
    description: a ding and a dent on a panel placed tilted and shifted in the scanner's world (nothing is z-up)
    pose: {rotate_deg: [25, -15, 40], translate_mm: [120, -60, 350]}
    deformations:
      - {type: dent, profile: cosine, position: [-45, -20], diameter_mm: 22, depth_mm: 0.8}
      - {type: ding, profile: cosine, position: [55, 35], diameter_mm: 18, depth_mm: 0.6}

  # Clean panels: no defect. Every detection is a false alarm.
  - name: clean_features
    description: no defect; a character line, handle, emblem and frame step
    panel: {shape: cylinder, axis: y, radius_mm: 1200, size_mm: [320, 240], corner_radius_mm: 10, border_roll_mm: 4}
    features:
      - {type: crease, point: [0, -60], direction_deg: 3, height_mm: 2.5, half_width_mm: 12, rounding_mm: 0.8}
      - {type: handle, center: [40, 10], pocket_mm: [170, 55], pocket_depth_mm: 16, corner_radius_mm: 20,
         wall_mm: 5, grip_mm: [140, 24], grip_offset_mm: [0, 8], grip_height_mm: 8}
      - {type: emblem, center: [-100, 30], size_mm: [50, 22], depth_mm: 1.2, corner_radius_mm: 11, wall_mm: 1.5}
      - {type: step, point: [0, 85], direction_deg: 0, height_mm: 12, width_mm: 5}
    deformations: []
  - name: clean_noisy
    description: no defect; plain cylinder panel at the highest noise with ripple and many outliers
    scanner:
      noise_sigma_mm: 0.2
      ripple: {amplitude_mm: 0.08, wavelength_mm: 22}
      outliers: {count: 80, distance_mm: [2, 40]}
    deformations: []
  - name: clean_saddle_sparse
    description: no defect; saddle panel, coarse scan with sparse patches and border holes
    panel: {shape: saddle, radii_mm: [800, 1000], size_mm: [260, 200], corner_radius_mm: 10, border_roll_mm: 4}
    scanner:
      spacing_mm: 1.8
      holes: {count: 6, radius_mm: [4, 10], on_border: true}
      density_patches: {count: 3, radius_mm: [25, 40], keep_fraction: 0.4}
    deformations: []
