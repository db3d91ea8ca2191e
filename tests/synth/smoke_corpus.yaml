# A small corpus for the test suite: the generator and the evaluator, not a detection figure.
# Small scans (points_budget) so that 30 scenes are made in seconds.
distributions:
  seed: 900
  scenes: 30
  split: {train: [1, 15], test: [16, 25], sealed: [26, 30]}
  points_budget: 40000
  spacing_mm: [0.5, 4]
  crop_mm: [150, 400]
