sensor: robot
pose:
  position: [0.6, 2.4, 1.2]
  orientation: {w: 0.98, x: 0, y: 0, z: -0.17}
  frame: camera
cloud: scan.pcd
cloud_frame: world
