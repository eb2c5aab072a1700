map: m.txt
cell_size: 0.25
wall_hht: 0.5-
start: {cell: [2222222222221, 1], yaw: 1.57}
goal: {cell: [6, 3]}
goal_radius: 0.2
max, [3, 3]], lo}
