# Section 7.2 of the dissertation, scenario 3: the food-serving task of figure 7.1 with a
# PR2-like robot (sideways grasps only) and a Baxter-like robot (top-down grasps only), as in
# tables 7.1 and 7.2. The PR2 cannot grasp the apple; the orange is at the edge of the
# Baxter's reach, so with the grasp score the OR goes to the apple, placed by the Baxter; the
# PR2 takes the teapot and the Baxter the burger (out of the PR2's reach), as in the tables.
name: food serving, scenario 3
task: (AND (THEN (PLACE cup) (AND (PLACE sugar) (PLACE teapot))) (THEN (PLACE sandwich) (OR (PLACE orange) (PLACE apple)) (PLACE burger)))
robots:
  - {profile: pr2, base: [0.0, -0.6, 90]}
  - {profile: baxter, base: [0.0, 0.6, -90]}
objects:
  - {name: cup, shape: {cylinder: {radius: 0.032, height: 0.09}}, at: [-0.10, 0.06], goal: [0.30, 0.05]}
  - {name: sugar, shape: {box: {size: [0.062, 0.062, 0.07]}}, at: [-0.20, 0.20], goal: [0.22, 0.14]}
  - {name: teapot, shape: {cylinder: {radius: 0.033, height: 0.12}}, at: [0.20, -0.02], goal: [0.38, 0.12]}
  - {name: sandwich, shape: {box: {size: [0.10, 0.05, 0.04]}}, at: [0.15, -0.18, 90], goal: [-0.30, -0.10]}
  - {name: orange, shape: {ball: {radius: 0.03}}, at: [0.05, -0.30], goal: [0.30, -0.10]}
  - {name: apple, shape: {ball: {radius: 0.031}}, at: [-0.18, -0.05], goal: [0.30, -0.10]}
  - {name: burger, shape: {cylinder: {radius: 0.03, height: 0.07}}, at: [0.05, 0.24], goal: [-0.20, -0.18]}
seed: 1
