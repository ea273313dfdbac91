# Intrinsics (pixels) of the depth images; depth_scale in metres per unit.
width: 96
height: 56
fx: 50.58144601348619
fy: 50.51333714759986
cx: 47.5
cy: 27.5
depth_scale: 0.0002
