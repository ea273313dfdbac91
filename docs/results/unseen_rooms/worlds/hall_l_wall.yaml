name: hall_l_wall
mesh: hall_l_wall.obj
box: {min: [-15, -15, 0], max: [15, 15, 10]}
resolution: 0.3
human:
  position: [0.0, -7.5, 1.85]
  yaw: 1.5707963267948966
human_range: 10
human_fov_fraction: 0.4
