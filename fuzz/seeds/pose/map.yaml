position: [1, -2, 0.5]
orientation: {w: 0.7071, x: 0, y: 0, z: 0.7071}
