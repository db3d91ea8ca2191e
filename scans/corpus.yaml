# The evaluation corpus: 200 scenes drawn from distributions (docs/scans.md, "The corpus"),
# wide enough that what is tuned on it carries over to scans it has not seen, and split so
# that the figures stay honest:
#   train  (scenes 1-100):   every threshold, bound or weight is chosen here, and only here;
#   test   (scenes 101-170): reported beside train in docs/results.md (scripts/results);
#   sealed (scenes 171-200): scored once per change that touches detection, in the change's
#                            closing note; nothing is ever tuned on it.
# Scene k is drawn from seed + k alone: adding scenes, or reading fewer, never changes one.
# Make a split with:   dingdent synth scans/corpus.yaml --split train --output build/corpus/train --jobs 2
# Car-model scenes and real-scan scenes need ../shared/data (or $DINGDENT_DATA_DIR); without it
# they are left out with a warning.
description: randomized scan corpus with a train / test / sealed split
distributions:
  seed: 14000
  scenes: 200
  split: {train: [1, 100], test: [101, 170], sealed: [171, 200]}
  points_budget: 800000       # a crop shrinks (then the spacing grows) to stay within it
  clean_share: 0.25           # scenes without a defect: everything found there is false
  model_share: 0.45           # crops of the car model's body panels
  real_share: 0.06            # defects pushed into the real stereo scan
  background_share: 0.2       # a wall behind and/or a neighbouring panel across a gap
  two_pass_share: 0.15        # two overlapping passes, misregistered by 0.01-0.05 mm
  spacing_mm: [0.1, 4]        # log-uniform
  noise_sigma_mm: [0.01, 0.3] # log-uniform, growing with incidence
  crop_mm: [150, 700]         # log-uniform, aspect 0.6-1
  defects_per_scene: [1, 6]
  depth_to_noise: [3, 50]     # log-uniform, against the noise and the ripple's RMS together
  min_size_mm: [5, 15]        # the operator's range, drawn per scene
  max_size_mm: [30, 60]
