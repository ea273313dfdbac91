# A robot depth frame: D455 at (0.6, 2.4, 1.2) with yaw -0.35 rad.
sensor: robot
pose:
  position: [0.6, 2.4, 1.2]
  orientation: {w: 0.984727, x: 0.0, y: 0.0, z: -0.174108}   # yaw -0.35 rad about z
  frame: body
depth: robot_depth.png
depth_scale: 0.001                    # millimetres
