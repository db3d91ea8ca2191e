fitted_on: corpus train split (scenes 1-100 of scans/corpus.yaml, seed 14000), default chain
intercept: -5.26207
features:
  - {name: depth_to_noise, weight: 0, mean: 3.14163, scale: 1.27683}
  - {name: depth_to_scatter, weight: 0.293832, mean: 2.85773, scale: 1.25895}
  - {name: samples_across, weight: 0.596037, mean: 2.81311, scale: 0.772486}
  - {name: width_to_min_size, weight: -0.316773, mean: 0.633113, scale: 0.671141}
  - {name: footprint_fill, weight: -0.326835, mean: 0.590427, scale: 0.30696}
  - {name: compactness, weight: -0.341677, mean: 0.483854, scale: 0.261515}
  - {name: surround_coverage, weight: 2.18321, mean: 0.724164, scale: 0.202668}
  - {name: dominance, weight: 0.502447, mean: 0.798312, scale: 0.336012}
  - {name: steepness, weight: 0.295565, mean: -0.34746, scale: 2.02108}
  - {name: depth_to_height, weight: -0.402485, mean: -2.51515, scale: 1.33517}
  - {name: footprint_coverage, weight: 2.44295, mean: -1.21715, scale: 0.828125}
  - {name: is_ding, weight: -0.127497, mean: 0.23523, scale: 0.424143}
  - {name: area_to_min_disc, weight: 1.54124, mean: 0.431583, scale: 1.42787}
  - {name: continuation, weight: -1.32654, mean: 0.240767, scale: 0.297138}
