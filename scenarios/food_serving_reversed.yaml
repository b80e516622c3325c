# Scenario 1 of section 7.2 with the robots' roles reversed (grove's first reproduction, kept
# as a variant): a PR2-like robot whose slim fingers may grasp low objects sideways (9 cm
# opening) and a Baxter-like robot (top-down grasps, 7 cm opening) on either side of the
# table, so here the Baxter is the one that cannot grasp some objects (in the dissertation it
# is the PR2). The cup, the teapot and the apple are too wide
# for the Baxter's gripper; the cup stands nearer the Baxter, so allocating by distance alone
# sends the Baxter to it first.
name: food serving, scenario 1 with the roles reversed
task: (AND (THEN (PLACE cup) (AND (PLACE sugar) (PLACE teapot))) (THEN (PLACE sandwich) (OR (PLACE orange) (PLACE apple)) (PLACE burger)))
robots:
  - profile:
      name: pr2
      reach: {shoulder: [0.0, -0.19, 0.25], min_distance: 0.15, max_distance: 0.82}
      arm_speed: 0.3
      gripper: {max_opening: 0.09, finger_depth: 0.05, finger_width: 0.02, approaches: [sideways]}
    base: [0.0, -0.6, 90]
  - {profile: baxter, base: [0.0, 0.6, -90]}
objects:
  - {name: cup, shape: {cylinder: {radius: 0.036, height: 0.09}}, at: [0.12, 0.08], goal: [0.30, 0.05]}
  - {name: sugar, shape: {box: {size: [0.05, 0.05, 0.07]}}, at: [0.22, -0.12], goal: [0.22, 0.14]}
  - {name: teapot, shape: {cylinder: {radius: 0.037, height: 0.12}}, at: [0.10, -0.05], goal: [0.38, 0.12]}
  - {name: sandwich, shape: {box: {size: [0.10, 0.05, 0.04]}}, at: [-0.10, -0.15, 90], goal: [-0.30, -0.05]}
  - {name: orange, shape: {ball: {radius: 0.026}}, at: [-0.22, 0.22], goal: [0.30, -0.10]}
  - {name: apple, shape: {ball: {radius: 0.036}}, at: [0.05, 0.02], goal: [0.30, -0.10]}
  - {name: burger, shape: {cylinder: {radius: 0.03, height: 0.07}}, at: [-0.12, 0.24], goal: [-0.30, 0.06]}
seed: 1
