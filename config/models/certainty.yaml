fitted_on: corpus train split (scenes 1-100 of scans/corpus.yaml, seed 14000), default chain
intercept: -3.50063
features:
  - {name: depth_to_noise, weight: -0.642439, mean: 3.03849, scale: 1.14445}
  - {name: depth_to_scatter, weight: 1.33348, mean: 2.70877, scale: 1.13542}
  - {name: samples_across, weight: -1.90881, mean: 3.01843, scale: 0.804639}
  - {name: width_to_min_size, weight: 0.355327, mean: 0.675507, scale: 0.660293}
  - {name: footprint_fill, weight: 0.0652565, mean: 0.595092, scale: 0.335754}
  - {name: compactness, weight: 0.709296, mean: 0.49907, scale: 0.268563}
  - {name: surround_coverage, weight: 1.32201, mean: 0.722421, scale: 0.203561}
  - {name: dominance, weight: 0.581486, mean: 0.83778, scale: 0.291507}
  - {name: steepness, weight: -0.563002, mean: -0.22059, scale: 1.53424}
  - {name: depth_to_height, weight: -0.612691, mean: -2.67215, scale: 1.33653}
  - {name: footprint_points, weight: 2.40127, mean: 2.91583, scale: 1.31614}
  - {name: is_ding, weight: 0.0347988, mean: 0.239457, scale: 0.426752}
