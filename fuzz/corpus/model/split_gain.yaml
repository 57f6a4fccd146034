score_bins: 10
smoothing: 1
motion_split:
  translation_m: 0.02
  rotation_deg: 10
small_motion:
  single: [0, 0, 0, 0, 1, 0, 2, 4, 22, 287]
  multiple: [0, 0, 1, 1, 7, 3, 13, 10, 20, 39]
large_motion:
  single: [8, 11, 9, 10, 7, 7, 12, 9, 71, 1481]
  multiple: [10, 7, 10, 12, 21, 18, 44, 58, 111, 317]
levels:
  step_edges_m: [0.005]
  single: [662, 75]
  multiple: [77, 225]
split_gain:
  edges: [0.001, 0.003, 0.01, 0.03]
  single: [1212, 229, 268, 147, 85]
  multiple: [83, 82, 152, 141, 244]
