position: [0.0, 0.0, 1.6]
orientation: [1.0, 0.0, 0.0, 0.0]
frame: body
