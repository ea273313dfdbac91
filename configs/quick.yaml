# A quick look at the study: every environment and objective, 2 seeds, 90 s.
# A few minutes on a 2-core machine.
preset: paper_sim
study:
  environments: [room_small_single_wall, room_small_two_walls, room_small_multiple_obstacles, cave]
  objectives: [csqmi, roi_csqmi, oavi]
  seeds: 2
  duration_s: 90
trial:
  resolution: 0.3
  robot_extra_downsample: 4
