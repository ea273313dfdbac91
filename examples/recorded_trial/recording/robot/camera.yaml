# Intrinsics (pixels) of the depth images; depth_scale in metres per unit.
width: 48
height: 28
fx: 25.290723006743097
fy: 25.25666857379993
cx: 23.5
cy: 13.5
depth_scale: 0.0002
