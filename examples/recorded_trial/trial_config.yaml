# The recorded example: a 10 s trial in single_wall with small cameras, so
# that the recording stays small (about 70 KB), and a human who walks left
# and sends a second view at t = 5 s. Recorded with (from the repository root)
#
#   coexplore trial --env single_wall --objective oavi --seed 3 \
#       --config examples/recorded_trial/trial_config.yaml \
#       --out /tmp/trial --record examples/recorded_trial/recording
#
# and the trial's plans kept as expected_plans.csv (the replay must choose the same).
preset: paper_sim
study:
  environments: [single_wall]
  objectives: [oavi]
  seeds: 1
  duration_s: 10
trial:
  resolution: 0.3
  human_view_interval_s: 5
  robot_extra_downsample: 1  # a recording holds whole images
human_path:
  frame: world
  speed: 0.5
  yaw: follow
  waypoints: [[-4, -6.5]]
robot:
  camera: {width: 48, height: 28, hfov_deg: 87, vfov_deg: 58}
  max_range: 5.0
  downsample: 1
  no_return: max_range
  occupancy: {p_min: 0.1192, p_miss: 0.4}  # OctoMap's model, as recorded
human:
  camera: {width: 96, height: 56, hfov_deg: 87, vfov_deg: 58}
  max_range: 10.0
  downsample: 1
  fov_fraction: 0.4
  no_return: max_range
  occupancy: {p_miss: 0.4}
