# The paper's hardware setting (Table I) in simulation: the 4 x 5 x 2 m arena
# with an obstacle in front of the human, 120 s. The paper flew one run per
# objective; 10 seeds give a mean to set beside its curves
# (hardware_comparison.md, python/hardware_comparison.py).
preset: paper_hw
study:
  environments: [arena]
  objectives: [csqmi, roi_csqmi, oavi]
  seeds: 10
  duration_s: 120
trial:
  resolution: 0.2
  robot_extra_downsample: 4
robot:
  camera: d455
  max_range: 2.0
  downsample: 2
  no_return: max_range
human:
  camera: d455
  max_range: 6.0
  downsample: 4
  fov_fraction: 0.3
  no_return: max_range
objective:
  alpha_roi: 0.10
  alpha_pa: 0.15
  max_range: 2.0
planning:
  preset: paper_hw
