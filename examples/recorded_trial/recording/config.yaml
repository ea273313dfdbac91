# A recorded trial. Replay it with
#   coexplore replay --config config.yaml --human human --robot robot --out OUT
grid:
  min: [-15, -15, 0]
  max: [15, 15, 10]
  resolution: 0.3
robot:
  camera: {width: 48, height: 28, fx: 25.290723006743097, fy: 25.25666857379993, cx: 23.5, cy: 13.5}
  min_range: 0.1
  max_range: 5
  downsample: 1
  occupancy: {p_hit: 0.7, p_miss: 0.4, p_min: 0.1192, p_max: 0.971}
  no_return: max_range
human:
  camera: {width: 96, height: 56, fx: 50.58144601348619, fy: 50.51333714759986, cx: 47.5, cy: 27.5}
  min_range: 0.1
  max_range: 10
  downsample: 1
  occupancy: {p_hit: 0.7, p_miss: 0.4, p_min: 0.1192, p_max: 0.971}
  no_return: max_range
  fov_fraction: 0.4
objective:
  alpha_roi: 0.1
  alpha_pa: 0.15
  range_sigma: 0.1
  csqmi_band_sigmas: 6
  ray_spacing: 0
  max_range: 5
  planar_beams: 0
  clamped_cells_certain: true
planning:
  planning_rate_hz: 1
  mapping_rate_hz: 10
  min_informative_score: 0
  when_uninformative: toward_roi
  primitives:
    v_max: 0.75
    yaw_rates: [-0.25, -0.16666666666666669, -0.083333333333333343, 0, 0.083333333333333315, 0.16666666666666669, 0.25]
    vertical_speeds: [-0.25, 0, 0.25]
    duration: 2
    blend_time: 0.5
    sample_step: 0.14999999999999999
    turn_yaw_rate: 0.25
  collision:
    robot_radius: 0.29999999999999999
    safety_margin: 0.14999999999999999
    unknown: blocked
    start_footprint_free: true
replay:
  objective: oavi
