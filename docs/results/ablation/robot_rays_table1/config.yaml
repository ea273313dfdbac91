preset: paper_sim
study:
  environments:
  - single_wall
  - two_walls
  - multiple_obstacles
  - cave
  objectives:
  - csqmi
  - roi_csqmi
  - oavi
  seeds: 10
  first_seed: 0
  duration_s: 600
trial:
  resolution: 0.3
  robot_extra_downsample: 1
robot:
  camera: d455
  max_range: 5.0
  downsample: 2
  no_return: max_range
  occupancy:
    p_min: 0.1192
    p_miss: 0.4
human:
  camera: d455
  max_range: 10.0
  downsample: 4
  fov_fraction: 0.4
  no_return: max_range
  occupancy:
    p_miss: 0.4
objective:
  alpha_roi: 0.1
  alpha_pa: 0.15
  max_range: 5.0
planning:
  preset: paper_sim
  planning_rate_hz: 1.0
  mapping_rate_hz: 10.0
