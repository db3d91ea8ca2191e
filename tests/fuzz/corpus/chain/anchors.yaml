base: &b {type: filters.statistical_outlier, mean_k: 8}
pipeline:
  - *b
  - {type: filters.passthrough}
