# Likelihood model (paper Sec. V-D) fitted from simulated training pushes.
# Made by: singulate fit-likelihood out/tc4 --out assets/models/likelihood_trained.yaml --bins 10 --feature dense_score --levels-step-edges 0.005   (singulate 0.1.0)
# Training set: episode logs of 60 episodes of `singulate batch` out/tc4: --scenarios scenarios/training_clutter.yaml (seed 601) --strategies fixed adaptive --episodes 30 (executable hash 12dc9cadd2236dac)
# 60 sequences, 1877 segments, 3759 pushes. Histogram examples (evaluated pushes):
#   small motion: single 294, multiple 88
#   large motion: single 1639, multiple 607
# Kept out: topology change 1070, no motion 61, no transform 0.
# Levels (the first evaluated push of each segment): single 764, multiple 298.
# Feature, motion split and smoothing: below (LikelihoodModel, src/perception/likelihood_model.h).
score_bins: 10
smoothing: 1
motion_split:
  translation_m: 0.02
  rotation_deg: 10
small_motion:
  single: [0, 0, 0, 0, 1, 0, 1, 4, 7, 281]
  multiple: [0, 0, 0, 0, 3, 6, 11, 16, 11, 41]
large_motion:
  single: [9, 8, 10, 9, 3, 12, 11, 6, 32, 1539]
  multiple: [1, 11, 7, 10, 16, 21, 44, 59, 103, 335]
levels:
  step_edges_m: [0.005]
  single: [689, 75]
  multiple: [79, 219]
