# A cluttered pile of the training item set only: the item types that no paper pile
# (paper_*.yaml) uses. Episodes on it are labelled training pushes for the likelihood
# model (`singulate fit-likelihood BATCH_DIR`): single items among neighbours and
# multi-item units as the loop meets them, with items disjoint from the evaluation piles.
name: training_clutter
seed: 601
items:
  - {type: box_flat, count: 2}
  - {type: can_bands, count: 1}
  - {type: green_box, count: 2}
  - {type: green_cylinder, count: 1}
  - {type: green_l, count: 2}
  - {type: toiletry_soap, count: 2}
  - {type: toy_t, count: 2}
pile: {centre: [0.6, -0.15], spread: 0.05, drop_height: 0.01}
robot: {torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
