name: room
description: seed
mesh: room.obj
mesh_scale: 1.0
box: {min: [-1, -1, -1], max: [5, 5, 4]}
resolution: 0.3
human:
  position: [1, 1, 1.5]
  yaw: 0.5
human_range: 4
human_fov_fraction: 0.4
