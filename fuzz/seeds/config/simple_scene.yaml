# simple_scene: a floor, a wall at x = 6.15 m and a box in front of it
# (see make_scene.py). Sensor values are the paper's Table I (simulation).
grid:
  min: [-1.5, -6.0, -0.9]     # a multiple of the resolution: cells align with OctoMap voxels
  max: [10.5, 6.0, 3.9]       # holds the whole 10 m ROI frustum
  resolution: 0.3
human:
  camera: d455
  min_range: 0.1
  max_range: 10.0
  downsample: 4
  fov_fraction: 0.4
  no_return: ignore
  occupancy: {p_hit: 0.7, p_miss: 0.4, p_min: 0.1192, p_max: 0.971}
robot:
  camera: d455
  min_range: 0.1
  max_range: 5.0
  downsample: 2
  no_return: max_range        # zero-depth pixels clear free space out to 5 m
  occupancy: {p_hit: 0.7, p_miss: 0.4, p_min: 0.1192, p_max: 0.971}
