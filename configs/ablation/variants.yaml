# The ablation of issue 16: the choices the paper leaves open that can move
# claims 1 and 5, each a variant of the paper study with fewer seeds. A variant
# is a set of keys laid over the base config (maps are merged, anything else
# replaced). The base is the study with rooms filling the map box and
# OctoMap's occupancy model; configs/paper_sim.yaml takes its defaults from
# this table (docs/DECISIONS.md, Ablation). python/ablation.py writes each
# variant's config and runs its study; python/ablation_summary.py tabulates them.
base: ../paper_sim_whole_box.yaml
seeds: 10
variants:
  baseline: {}
  # planning.when_uninformative: what to fly when no forward primitive scores
  # above min_informative_score (ours: toward_roi; the paper: a plain argmax).
  fallback_argmax: {planning: {when_uninformative: argmax}}
  fallback_straight: {planning: {when_uninformative: straight}}
  fallback_turn: {planning: {when_uninformative: turn}}
  min_informative_1e-3: {planning: {min_informative_score: 0.001}}
  # Clamped cells keep their entropy in the objectives (Eq. 3 read literally).
  clamped_uncertain: {objective: {clamped_cells_certain: false}}
  # The occupancy model's floor: a lower free clamp lets a fully seen cell fall
  # to H(0.07) = 0.37 bits (the paper's hardware curves end at 0.35-0.42 of
  # their start; ours at 0.52); with p_miss 0.3 it gets there in fewer scans.
  model_pmin_0.07: {robot: {occupancy: {p_min: 0.07}}}
  model_pmin_0.07_pmiss_0.3:
    robot: {occupancy: {p_min: 0.07, p_miss: 0.3}}
    human: {occupancy: {p_miss: 0.3}}
  # OAVI's sum over each distinct cell the viewpoint's rays touch, once.
  oavi_distinct_cells: {objective: {oavi_sum: distinct_cells}}
  # Table I's 2x robot downsampling alone (ours adds every 4th ray on top).
  robot_rays_table1: {trial: {robot_extra_downsample: 1}}
  # The FoV percentage as a share of the image's area, not of each side.
  fov_of_area: {human: {fov_fraction_of: area}}
  # The paper's rooms are "room_small_*": ours fill the whole 30 x 30 x 10 m map
  # box. The built-in room_small_* worlds hold the same obstacles in a
  # 16 x 20 x 5 m room inside the box; the cave as it is.
  small_rooms:
    study:
      environments: &small_rooms [room_small_single_wall, room_small_two_walls, room_small_multiple_obstacles,
                                  cave]
  # The two single choices that reproduced the most claims, together.
  fov_of_area+model_pmin_0.07_pmiss_0.3:
    human: {fov_fraction_of: area, occupancy: {p_miss: 0.3}}
    robot: {occupancy: {p_min: 0.07, p_miss: 0.3}}
  # The single choices that reproduced the most claims, each in the small rooms.
  small_rooms+fov_of_area:
    study: {environments: *small_rooms}
    human: {fov_fraction_of: area}
  small_rooms+model_pmin_0.07_pmiss_0.3:
    study: {environments: *small_rooms}
    robot: {occupancy: {p_min: 0.07, p_miss: 0.3}}
    human: {occupancy: {p_miss: 0.3}}
  small_rooms+fov_of_area+model_pmin_0.07_pmiss_0.3:
    study: {environments: *small_rooms}
    human: {fov_fraction_of: area, occupancy: {p_miss: 0.3}}
    robot: {occupancy: {p_min: 0.07, p_miss: 0.3}}
