# The paper's simulation study (section IV-A, Table I): 4 environments x
# 3 objectives x 30 seeds x 600 s = 360 trials, 60 hours of simulated time.
preset: paper_sim
# The rooms are the paper's room_small_*: its obstacles in a 16 x 20 x 5 m room
# inside the 30 x 30 x 10 m map box; the occupancy floor is its curves'
# (docs/DECISIONS.md, Ablation; the table: docs/results/ablation/).
study:
  environments: [room_small_single_wall, room_small_two_walls, room_small_multiple_obstacles, cave]
  objectives: [csqmi, roi_csqmi, oavi]
  seeds: 30
  first_seed: 0
  duration_s: 600
trial:
  resolution: 0.3
  # Every 4th ray of the robot's 424 x 240 image (107 x 61 rays over the whole
  # FoV, 0.8 deg apart). study/test/trial_test.cc shows the map is the same.
  robot_extra_downsample: 4
robot:
  camera: d455
  max_range: 5.0
  downsample: 2
  no_return: max_range
  occupancy: {p_min: 0.07, p_miss: 0.3}
human:
  camera: d455
  max_range: 10.0
  downsample: 4
  fov_fraction: 0.4
  no_return: max_range
  occupancy: {p_miss: 0.3}  # the clamping bounds are the robot's (one map)
objective:
  alpha_roi: 0.10
  alpha_pa: 0.15
  max_range: 5.0
planning:
  preset: paper_sim
  planning_rate_hz: 1.0
  mapping_rate_hz: 10.0
