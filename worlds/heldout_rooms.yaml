# A held-out world (README, "Held-out worlds"): no training run uses it.
map: heldout_rooms.txt
cell_size: 0.25
wall_height: 0.5
goal_radius: 0.2
time_limit_s: 150
robot: ../robots/turtlebot3_burger/turtlebot3_burger.urdf
dynamic_obstacles:
  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[5, 22], [5, 8]], loop: true}
