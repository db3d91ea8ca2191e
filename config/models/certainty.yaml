fitted_on: corpus train split (scenes 1-100 of scans/corpus.yaml, seed 14000), default chain
intercept: -4.92005
features:
  - {name: depth_to_noise, weight: -0.0373015, mean: 3.13896, scale: 1.27918}
  - {name: depth_to_scatter, weight: 0.48134, mean: 2.83989, scale: 1.26399}
  - {name: samples_across, weight: 0.402667, mean: 2.84646, scale: 0.752734}
  - {name: width_to_min_size, weight: -0.531951, mean: 0.649267, scale: 0.661607}
  - {name: footprint_fill, weight: -0.426581, mean: 0.584314, scale: 0.319261}
  - {name: compactness, weight: -0.198769, mean: 0.471154, scale: 0.26089}
  - {name: surround_coverage, weight: 1.77174, mean: 0.713803, scale: 0.20044}
  - {name: dominance, weight: 0.520203, mean: 0.803519, scale: 0.326093}
  - {name: steepness, weight: 0.395521, mean: -0.274042, scale: 1.69713}
  - {name: depth_to_height, weight: -0.380523, mean: -2.56809, scale: 1.31694}
  - {name: footprint_coverage, weight: 2.55141, mean: -1.24916, scale: 0.838526}
  - {name: is_ding, weight: -0.0449537, mean: 0.231226, scale: 0.421617}
  - {name: area_to_min_disc, weight: 1.65095, mean: 0.415505, scale: 1.40079}
