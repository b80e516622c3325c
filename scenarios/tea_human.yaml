# Section 6.2 of the dissertation: the tea-making task of figure 6.1 with a person and a
# Baxter-like robot on opposite sides of the table (figure 6.4). The robot starts on the cup,
# the nearest object to its gripper; the person goes for the cup too (see
# tea_human_person.yaml), so they collide, and the answers (tea_human_answers.txt) let the robot
# go on with the cup and then stop it on the apple, which the person finishes (figure 6.5).
#   grove run --scenario scenarios/tea_human.yaml --person scenarios/tea_human_person.yaml \
#             --answers scenarios/tea_human_answers.txt
name: tea making with a person (figure 6.5)
task: (THEN (AND (PLACE cup) (PLACE teapot)) (AND (PLACE apple) (PLACE burger)))
robots:
  - {name: human-1, profile: human, base: [0.0, -0.6, 90]}
  - {name: baxter-2, profile: baxter, base: [0.0, 0.6, -90]}
objects:
  - {name: cup, shape: {cylinder: {radius: 0.03, height: 0.09}}, at: [0.05, 0.12], goal: [0.30, 0.22]}
  - {name: teapot, shape: {cylinder: {radius: 0.032, height: 0.12}}, at: [-0.22, -0.05], goal: [-0.36, -0.20]}
  - {name: apple, shape: {ball: {radius: 0.03}}, at: [0.26, 0.10], goal: [0.12, -0.22]}
  - {name: burger, shape: {cylinder: {radius: 0.03, height: 0.07}}, at: [-0.16, 0.22], goal: [-0.32, 0.10]}
seed: 1
