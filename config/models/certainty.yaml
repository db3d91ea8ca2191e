fitted_on: corpus train split (scenes 1-100 of scans/corpus.yaml, seed 14000), default chain
intercept: -4.87419
features:
  - {name: depth_to_noise, weight: 0, mean: 3.12806, scale: 1.28735}
  - {name: depth_to_scatter, weight: 0.121559, mean: 2.84851, scale: 1.26942}
  - {name: samples_across, weight: 0.649821, mean: 2.80973, scale: 0.776497}
  - {name: width_to_min_size, weight: -0.220204, mean: 0.633582, scale: 0.672355}
  - {name: footprint_fill, weight: -0.354358, mean: 0.589257, scale: 0.308888}
  - {name: compactness, weight: -0.118795, mean: 0.490142, scale: 0.260148}
  - {name: surround_coverage, weight: 2.14096, mean: 0.72643, scale: 0.202868}
  - {name: dominance, weight: 0.558557, mean: 0.796976, scale: 0.335072}
  - {name: steepness, weight: 0.215014, mean: -0.326106, scale: 1.99823}
  - {name: depth_to_height, weight: -0.22199, mean: -2.51412, scale: 1.33505}
  - {name: footprint_coverage, weight: 2.07409, mean: -1.21412, scale: 0.826792}
  - {name: is_ding, weight: -0.159824, mean: 0.232521, scale: 0.422439}
  - {name: area_to_min_disc, weight: 1.42147, mean: 0.434534, scale: 1.42356}
  - {name: continuation, weight: -1.38856, mean: 0.245638, scale: 0.301452}
