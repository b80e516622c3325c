# Future work 10.2.2 of the dissertation: one person with two robots on the food-serving task of
# figure 7.1 — the person at one end of the table, a PR2-like robot and a Baxter-like robot at
# the sides. The person goes for the nearest eligible object (no order); every collision with a
# robot is settled by asking (answers from --answers, else yes).
#   grove run --scenario scenarios/tea_human_two_robots.yaml --json
name: food serving, one person and two robots
task: (AND (THEN (PLACE cup) (AND (PLACE sugar) (PLACE teapot))) (THEN (PLACE sandwich) (OR (PLACE orange) (PLACE apple)) (PLACE burger)))
robots:
  - {name: human-1, profile: human, base: [-0.7, 0.0, 0]}
  - {name: pr2-2, profile: pr2, base: [0.0, -0.6, 90]}
  - {name: baxter-3, profile: baxter, base: [0.0, 0.6, -90]}
objects:
  - {name: cup, shape: {cylinder: {radius: 0.03, height: 0.09}}, at: [0.12, 0.08], goal: [0.30, 0.05]}
  - {name: sugar, shape: {box: {size: [0.05, 0.05, 0.07]}}, at: [0.22, -0.12], goal: [0.22, 0.14]}
  - {name: teapot, shape: {cylinder: {radius: 0.032, height: 0.12}}, at: [0.10, -0.05], goal: [0.38, 0.12]}
  - {name: sandwich, shape: {box: {size: [0.10, 0.05, 0.04]}}, at: [-0.10, -0.15, 90], goal: [-0.30, -0.05]}
  - {name: orange, shape: {ball: {radius: 0.026}}, at: [-0.22, 0.22], goal: [0.30, -0.10]}
  - {name: apple, shape: {ball: {radius: 0.03}}, at: [0.05, 0.02], goal: [0.30, -0.10]}
  - {name: burger, shape: {cylinder: {radius: 0.03, height: 0.07}}, at: [-0.12, 0.24], goal: [-0.30, 0.06]}
seed: 1
