# Section 7.2 of the dissertation, scenario 1: the food-serving task of figure 7.1 with a
# PR2-like robot (sideways grasps only: its wrist must clear the table, so it cannot grasp the
# low, round apple and orange or the flat sandwich) and a Baxter-like robot (top-down grasps
# only, 7 cm opening: it can grasp everything, some objects barely) on either side of the
# table (tables 7.1 and 7.2). The cup stands nearer the Baxter, which grasps it poorly, so
# allocating by distance alone sends the Baxter to it first; with the grasp score the PR2
# takes it. Allocation by distance alone sends the PR2 to the sandwich, which it cannot grasp.
name: food serving, scenario 1
task: (AND (THEN (PLACE cup) (AND (PLACE sugar) (PLACE teapot))) (THEN (PLACE sandwich) (OR (PLACE orange) (PLACE apple)) (PLACE burger)))
robots:
  - {profile: pr2, base: [0.0, -0.6, 90]}
  - {profile: baxter, base: [0.0, 0.6, -90]}
objects:
  - {name: cup, shape: {cylinder: {radius: 0.032, height: 0.09}}, at: [0.12, 0.08], goal: [0.30, 0.05]}
  - {name: sugar, shape: {box: {size: [0.062, 0.062, 0.07]}}, at: [0.22, -0.12], goal: [0.22, 0.14]}
  - {name: teapot, shape: {cylinder: {radius: 0.033, height: 0.12}}, at: [0.10, -0.05], goal: [0.38, 0.12]}
  - {name: sandwich, shape: {box: {size: [0.10, 0.05, 0.04]}}, at: [-0.10, -0.15, 90], goal: [-0.30, -0.10]}
  - {name: orange, shape: {ball: {radius: 0.03}}, at: [-0.22, 0.22], goal: [0.30, -0.10]}
  - {name: apple, shape: {ball: {radius: 0.031}}, at: [0.05, 0.02], goal: [0.30, -0.10]}
  - {name: burger, shape: {cylinder: {radius: 0.03, height: 0.07}}, at: [-0.12, 0.24], goal: [-0.20, -0.18]}
seed: 1
