# The order the person of tea_human.yaml goes for objects in (figure 6.5): the cup, the teapot,
# then the apple; the burger is left to the robot.
[cup, teapot, apple]
