# A held-out world (README, "Held-out worlds"): no training run uses it.
map: heldout_zigzag.txt
cell_size: 0.25
wall_height: 0.5
goal_radius: 0.2
time_limit_s: 240
robot: ../robots/turtlebot3_burger/turtlebot3_burger.urdf
