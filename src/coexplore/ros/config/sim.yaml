# The engine's config for coexplore_sim_node's built-in worlds (single_wall,
# two_walls, multiple_obstacles, their room_small_* versions, cave: a
# 30 x 30 x 10 m box): the file
# `coexplore map` and `coexplore_node ~config` take. Every sensor key is
# written out, so that a study config with the same sections (and
# trial.robot_extra_downsample: 1) runs the same trial through `coexplore trial`.
grid:
  min: [-15, -15, 0]
  max: [15, 15, 10]
  resolution: 0.3
robot:
  camera: d455
  min_range: 0.1
  max_range: 5.0
  # Every 8th pixel of the 848 x 480 image: 106 x 60 rays, the ray density of
  # the paper study (configs/paper_sim.yaml: 2x, then every 4th ray).
  downsample: 8
  occupancy: {p_hit: 0.7, p_miss: 0.4, p_min: 0.1192, p_max: 0.971}
  no_return: max_range
human:
  camera: d455
  min_range: 0.1
  max_range: 10.0
  downsample: 4
  occupancy: {p_hit: 0.7, p_miss: 0.4, p_min: 0.1192, p_max: 0.971}
  no_return: max_range
  fov_fraction: 0.4
objective:
  alpha_roi: 0.10
  alpha_pa: 0.15
  max_range: 5.0
planning:
  preset: paper_sim
  planning_rate_hz: 1.0
  mapping_rate_hz: 10.0
