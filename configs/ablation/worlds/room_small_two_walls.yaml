# two_walls in a 16 x 20 x 5 m room inside the paper's map box (python/small_rooms.py)
name: room_small_two_walls
mesh: room_small_two_walls.obj
box: {min: [-15, -15, 0], max: [15, 15, 10]}
resolution: 0.3
human:
  position: [0, -9, 1.85]
  yaw: 1.5707963267948966
human_range: 10
human_fov_fraction: 0.4
