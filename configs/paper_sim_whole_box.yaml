# The paper study with rooms filling the whole 30 x 30 x 10 m map box and
# OctoMap's occupancy model: the ablation's base (docs/DECISIONS.md, Ablation;
# configs/paper_sim.yaml has the small rooms and a lower occupancy floor).
# It reproduces docs/results/paper_sim_whole_box/ (and the single-view trials
# configs/moving_human.yaml is compared with).
preset: paper_sim
study:
  environments: [single_wall, two_walls, multiple_obstacles, cave]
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
  occupancy: {p_min: 0.1192, p_miss: 0.4}
human:
  camera: d455
  max_range: 10.0
  downsample: 4
  fov_fraction: 0.4
  no_return: max_range
  occupancy: {p_miss: 0.4}
objective:
  alpha_roi: 0.10
  alpha_pa: 0.15
  max_range: 5.0
planning:
  preset: paper_sim
  planning_rate_hz: 1.0
  mapping_rate_hz: 10.0
