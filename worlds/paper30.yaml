# The paper's experiment (Section IV): a 30x30 grid, start (2, 2), goal (26, 2), and a second,
# slower robot as a dynamic obstacle. Map design and reasons: README.md in this folder.
map: paper30.txt
cell_size: 0.25               # metres per cell: the 30x30 grid is a 7.5 m x 7.5 m room
wall_height: 0.5
start: {cell: [2, 2], yaw: 0.0}
goal: {cell: [26, 2]}
goal_radius: 0.2
robot: ../robots/turtlebot3_burger/turtlebot3_burger.urdf
max_steps: 200                # grid tier: about 4x the 47.7-cell optimum
time_limit_s: 150             # physics tier: about 2.6x the 11.9 m optimum at the Burger's 0.21 m/s
dynamic_obstacles:
  # Patrols the only gap over the barrier, across the optimal route, at half the robot's speed.
  - {radius: 0.1, speed_ratio: 0.5, waypoints: [[14, 20], [14, 28]], loop: true}
