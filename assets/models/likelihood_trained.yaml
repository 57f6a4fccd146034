# Likelihood model (paper Sec. V-D) fitted from simulated training pushes.
# Made by: singulate fit-likelihood out/tc2 --out assets/models/likelihood_trained.yaml --bins 10 --feature dense_score --levels-step-edges 0.005   (singulate 0.1.0)
# Training set: episode logs of 60 episodes of `singulate batch` out/tc2: --scenarios scenarios/training_clutter.yaml (seed 601) --strategies fixed adaptive --episodes 30 (executable hash ceeb0706b7085a78)
# 60 sequences, 1931 segments, 4088 pushes. Histogram examples (evaluated pushes):
#   small motion: single 364, multiple 94
#   large motion: single 1887, multiple 566
# Kept out: topology change 1125, no motion 52, no transform 0.
# Levels (the first evaluated push of each segment): single 750, multiple 307.
# Feature, motion split and smoothing: below (LikelihoodModel, src/perception/likelihood_model.h).
score_bins: 10
smoothing: 1
motion_split:
  translation_m: 0.02
  rotation_deg: 10
small_motion:
  single: [0, 0, 0, 0, 0, 1, 3, 2, 11, 347]
  multiple: [0, 0, 0, 2, 7, 11, 8, 20, 13, 33]
large_motion:
  single: [12, 5, 7, 7, 8, 13, 8, 14, 67, 1746]
  multiple: [9, 9, 9, 7, 15, 19, 31, 67, 98, 302]
levels:
  step_edges_m: [0.005]
  single: [683, 67]
  multiple: [82, 225]
