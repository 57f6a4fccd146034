# A textureless pile of uniformly green items (paper Sec. VI-D, Fig. 9).
name: green_items
seed: 105
items:
  - {type: green_box, count: 3}
  - {type: green_l, count: 2}
pile: {centre: [0.6, -0.15], spread: 0.05, drop_height: 0.01}
robot: {torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
