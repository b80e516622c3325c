# Figure 5.4 of the dissertation: the EKET base built by one Baxter-like robot while a person
# disturbs it (scenarios/eket_faults_disturb.yaml) and answers its questions
# (scenarios/eket_faults_answers.txt). The legs, bars and top are placed one after the other.
name: EKET with faults (figure 5.4)
task: (THEN (PLACE green_leg) (PLACE pink_bar) (PLACE yellow_bar) (PLACE blue_leg) (PLACE purple_top))
robots:
  - {profile: baxter, base: [0.0, 0.6, -90]}
objects:
  - {name: green_leg, shape: {cylinder: {radius: 0.015, height: 0.10}}, at: [-0.20, 0.20], goal: [0.15, 0.10]}
  - {name: pink_bar, shape: {box: {size: [0.12, 0.03, 0.03]}}, at: [-0.10, 0.25], goal: [0.15, 0.00]}
  - {name: yellow_bar, shape: {box: {size: [0.12, 0.03, 0.03]}}, at: [0.00, 0.28], goal: [0.15, -0.10]}
  - {name: blue_leg, shape: {cylinder: {radius: 0.015, height: 0.10}}, at: [0.10, 0.30], goal: [0.25, 0.10]}
  - {name: purple_top, shape: {box: {size: [0.06, 0.06, 0.02]}}, at: [-0.25, 0.30], goal: [0.25, 0.00]}
seed: 1
