# Section 7.2 of the dissertation, scenario 3: the food-serving task of figure 7.1 with a
# PR2-like robot (sideways grasps, 9 cm opening) and a Baxter-like robot (top-down grasps,
# 7 cm opening). The cup, too wide for the Baxter's gripper, stands nearer the Baxter, so
# allocating by distance alone sends the Baxter to it first; the sugar and the burger are
# out of the PR2's reach.
name: food serving, scenario 3
task: (AND (THEN (PLACE cup) (AND (PLACE sugar) (PLACE teapot))) (THEN (PLACE sandwich) (OR (PLACE orange) (PLACE apple)) (PLACE burger)))
robots:
  - {profile: pr2, base: [0.0, -0.6, 90]}
  - {profile: baxter, base: [0.0, 0.6, -90]}
objects:
  - {name: cup, shape: {cylinder: {radius: 0.036, height: 0.09}}, at: [-0.10, 0.06], goal: [0.30, 0.05]}
  - {name: sugar, shape: {box: {size: [0.05, 0.05, 0.07]}}, at: [-0.20, 0.20], goal: [0.22, 0.14]}
  - {name: teapot, shape: {cylinder: {radius: 0.037, height: 0.12}}, at: [0.20, -0.02], goal: [0.38, 0.12]}
  - {name: sandwich, shape: {box: {size: [0.10, 0.05, 0.04]}}, at: [0.15, -0.18, 90], goal: [-0.30, -0.12]}
  - {name: orange, shape: {ball: {radius: 0.026}}, at: [0.0, -0.12], goal: [0.30, -0.10]}
  - {name: apple, shape: {ball: {radius: 0.036}}, at: [-0.18, -0.05], goal: [0.30, -0.10]}
  - {name: burger, shape: {cylinder: {radius: 0.03, height: 0.07}}, at: [0.05, 0.24], goal: [-0.30, 0.06]}
seed: 1
