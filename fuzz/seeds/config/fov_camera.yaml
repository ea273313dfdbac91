grid: {min: [0, 0, 0], max: [4, 4, 2], resolution: 0.25}
robot:
  camera: {width: 64, height: 48, hfov_deg: 87, vfov_deg: 58}
  max_range: 5
  no_return: max_range
human:
  camera: {width: 32, height: 24, fx: 20, fy: 20, cx: 16, cy: 12}
  fov_fraction: 0.4
