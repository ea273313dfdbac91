# The human's one observation: head-mounted D455 at 1.6 m facing +x.
sensor: human
pose:
  position: [0.0, 0.0, 1.6]
  orientation: [1.0, 0.0, 0.0, 0.0]   # qw, qx, qy, qz
  frame: body                         # x forward, z up; the camera looks along x
cloud: human_cloud.ply                # camera frame (z forward, x right, y down)
