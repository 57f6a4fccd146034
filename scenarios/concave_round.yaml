# Concave, round and flat items mixed, 10 in all: the L, T and cross toys, a jar and cans
# that can lie on their side, flat toiletries and striped boxes. A composition of this
# project's own (no paper pile has it), for grasp measurements on shapes whose footprint's
# centre can miss the material.
name: concave_round
seed: 211
items:
  - {type: toy_t, count: 1}
  - {type: green_l, count: 1}
  - {type: toy_cross, count: 1}
  - {type: toy_l, count: 1}
  - {type: toiletry_jar, count: 1}
  - {type: can_bands, count: 1}
  - {type: green_cylinder, count: 1}
  - {type: toiletry_soap, count: 1}
  - {type: box_stripes, count: 2}
pile: {centre: [0.6, -0.15], spread: 0.05, drop_height: 0.01}
robot: {torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
