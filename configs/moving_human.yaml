# A moving human (the paper's next step, section V): the human walks about
# 10 m past the obstacle at a slow, stop-and-look pace (5 cm/s: the walk takes
# about 200 s) with the head facing the way it walks, and sends a view every
# 30 s; the ROI is the union of the views. Otherwise
# configs/paper_sim_whole_box.yaml (rooms filling the map box, OctoMap's model),
# so seed for seed the single-view trials are docs/results/paper_sim_whole_box's.
preset: paper_sim
study:
  environments: [single_wall, two_walls, multiple_obstacles, cave]
  objectives: [csqmi, roi_csqmi, oavi]
  seeds: 5
  first_seed: 0
  duration_s: 600
trial:
  resolution: 0.3
  robot_extra_downsample: 4
  human_view_interval_s: 30
human_path:
  frame: world
  speed: 0.05
  yaw: follow
  waypoints:
    # The rooms: human at (0, -9) facing +y; left of the wall's (or the near
    # pillars') end, then forward into the far half (9.9 m).
    single_wall: [[-4, -6.5], [-5.2, -1.5]]
    two_walls: [[-4, -6.5], [-5.2, -1.5]]
    multiple_obstacles: [[-4, -6.5], [-5.2, -1.5]]
    # The cave: human at (0, -11); left of the pillar, then up the passage
    # towards chamber B (10.2 m).
    cave: [[-3.5, -8.5], [-1.5, -3]]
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
