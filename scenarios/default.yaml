# The default scenario: a PR2 at a table with a small mixed pile of textured items.
# Every key is optional; missing keys keep the defaults documented in
# sim/scenario/scenario.h. Positions are in the robot base frame (x forward, z up), metres.
name: default
seed: 1
table: {centre: [0.75, -0.1], size: [0.8, 1.2], height: 0.75, thickness: 0.04, friction: 0.9}
items:
  - {type: box_checker, count: 2}
  - {type: box_stripes, count: 1}
  - {type: cube_dots, count: 1}
  - {type: can_checker, count: 1}
  - {type: toy_l, count: 1}
  - {type: toy_cross, count: 1}
  - {type: box_blocks, count: 1}
pile: {centre: [0.6, -0.15], spread: 0.05, drop_height: 0.01}
workspace: {min: [0.35, -0.7, 0.7], max: [1.15, 0.5, 1.3]}
robot: {urdf: assets/pr2/pr2.urdf, torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5, min_range: 0.5, max_range: 4.0}
physics: {time_step: 0.004166666666666667, solver_iterations: 10}
