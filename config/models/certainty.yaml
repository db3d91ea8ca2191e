fitted_on: corpus train split (scenes 1-100 of scans/corpus.yaml, seed 14000), default chain
intercept: -4.06874
features:
  - {name: depth_to_noise, weight: 0.467759, mean: 2.94327, scale: 1.19603}
  - {name: depth_to_scatter, weight: 0.463088, mean: 2.61695, scale: 1.1761}
  - {name: samples_across, weight: 0.67812, mean: 2.8037, scale: 0.779536}
  - {name: width_to_min_size, weight: 0.89063, mean: 0.649921, scale: 0.666501}
  - {name: footprint_fill, weight: -0.332971, mean: 0.589458, scale: 0.317417}
  - {name: compactness, weight: 0.223411, mean: 0.495702, scale: 0.267768}
  - {name: surround_coverage, weight: 1.74393, mean: 0.734933, scale: 0.20555}
  - {name: dominance, weight: 0.261105, mean: 0.837826, scale: 0.296849}
  - {name: steepness, weight: 0.106258, mean: -0.218919, scale: 1.17562}
  - {name: depth_to_height, weight: -0.289332, mean: -2.8091, scale: 1.33989}
  - {name: footprint_coverage, weight: 2.87646, mean: -1.14811, scale: 0.826066}
  - {name: is_ding, weight: -0.128513, mean: 0.262865, scale: 0.44019}
