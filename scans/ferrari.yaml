# Ferrari set: panels of a real car's body (the Ferrari 458 Italia model in ../shared/data/
# ferrari_parts.npz, by vicent091036, via three.js's examples; docs/scans.md) with its design
# surfaces as they are: crowned skins, the door's shoulder line, handle pod and lock, the door's
# cut lines, the bonnet's side line, the rear fender's intake scoop. Clean crops (every
# detection is a false alarm from a design surface) and the same crops with dents and dings.
# Make them with:  dingdent synth scans/ferrari.yaml --output /tmp/ferrari/scans   (not committed)
# The model file resolves against $DINGDENT_DATA_DIR, else ../shared/data beside the checkout.
#
# Panel frame: z = `outside` (toward the scanner), y = `up` across it, x = y cross z; origin on
# the surface above `center_mm`. Left-side crops (outside -Y, up +Z): x = car X - centre X
# (toward the rear), y = car Z - centre Z (up). Bonnet (outside +Z, up +Y): x = car X - centre X,
# y = car Y - centre Y (toward the car's left... its +Y side).
defaults:
  seed: 458
  scanner:
    viewpoint: [60, 100, 720]
    spacing_mm: 1.0
    noise_sigma_mm: 0.05
    noise_incidence_gain: 0.5
    holes: {count: 2, radius_mm: [3, 8]}
    border: {roughness_mm: 2, band_mm: 4, sigma_mm: 0.2, mixed_pixel_fraction: 0.05, mixed_pixel_mm: 3}
    outliers: {count: 10, distance_mm: [3, 30]}
  operator: {min_size_mm: 8, max_size_mm: 50}

scans:
  # Left door, rear half: the handle pod (its top ~130 mm above the crop centre), the lock
  # (12 mm hole at [90, 15]), the shoulder line at y ~ +50..+60, the door's rear cut line
  # (a groove at x ~ 190-215) and a strip of the rear fender.
  - name: ferrari_door_clean
    description: left door, rear half (handle pod, lock, shoulder line, rear cut line); no defect
    panel: &door
      shape: model
      size_mm: [440, 320]
      model: {file: ferrari_parts.npz, part: body, outside: [0, -1, 0], up: [0, 0, 1], center_mm: [320, -1000, 660]}

  - name: ferrari_door_dented
    description: the same door crop with a dent beside the cut line, a ding under the shoulder line, a hammer dent and a small dent near the shoulder line
    panel: *door
    deformations:
      - {type: dent, profile: cosine, position: [170, -80], diameter_mm: 20, depth_mm: 0.5}
      - {type: ding, profile: gaussian, position: [130, 30], diameter_mm: 25, depth_mm: 0.4}
      - {type: dent, profile: hammer, position: [-100, -60], diameter_mm: 35, depth_mm: 1.5}
      - {type: dent, profile: cosine, position: [-150, 45], diameter_mm: 14, depth_mm: 0.35}

  # Left door, lower front: the plain crowned skin, the door's bottom edge (its cut line, ~118 mm
  # below the centre) and the sill under it, seen from above the sill.
  - name: ferrari_sill_dented
    description: left door's lower part and the sill, a dent beside the door's bottom cut line, a hammer dent, a shallow ding
    panel:
      shape: model
      size_mm: [450, 300]
      model: {file: ferrari_parts.npz, part: body, outside: [0, -1, 0], up: [0, 0, 1], center_mm: [-250, -1000, 420]}
    scanner: {viewpoint: [-40, 160, 700]}
    deformations:
      - {type: dent, profile: cosine, position: [20, -102], diameter_mm: 16, depth_mm: 0.5}
      - {type: dent, profile: hammer, position: [-100, 50], diameter_mm: 25, depth_mm: 1.0}
      - {type: ding, profile: cosine, position: [120, 0], diameter_mm: 20, depth_mm: 0.35}

  # Bonnet, left of centre: the strongly crowned skin and its side line (from y ~ 70 at the
  # crop's front edge to ~ 200 at its rear), the outer fender falling away beyond it.
  - name: ferrari_bonnet_clean
    description: bonnet, left of centre, with its side line; no defect
    panel: &bonnet
      shape: model
      size_mm: [500, 360]
      model: {file: ferrari_parts.npz, part: body, outside: [0, 0, 1], up: [0, 1, 0], center_mm: [-1600, 380, 1000]}
    scanner: {viewpoint: [-80, -120, 750]}

  - name: ferrari_bonnet_dented
    description: the same bonnet crop with a ding beside the side line, dents of 10-40 mm (one elongated)
    panel: *bonnet
    scanner: {viewpoint: [-80, -120, 750]}
    deformations:
      - {type: ding, profile: cosine, position: [0, 112], diameter_mm: 15, depth_mm: 0.6}
      - {type: dent, profile: cosine, position: [-120, -60], diameter_mm: 30, depth_mm: 0.8}
      - {type: dent, profile: gaussian, position: [150, -100], diameter_mm: 10, depth_mm: 0.4}
      - {type: dent, profile: cosine, position: [80, 10], diameter_mm: 40, depth_mm: 0.5, ellipticity: 0.5, orientation_deg: 20}

  # Rear fender in front of the wheel arch: the side intake scoop's swept surfaces and lips.
  - name: ferrari_fender_scoop_clean
    description: left rear fender with the intake scoop; no defect
    panel:
      shape: model
      size_mm: [450, 300]
      model: {file: ferrari_parts.npz, part: body, outside: [0, -1, 0], up: [0, 0, 1], center_mm: [800, -1000, 760]}
    scanner: {viewpoint: [-60, 80, 720]}
