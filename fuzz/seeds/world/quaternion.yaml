mesh: room.obj
box: {min: [-1, -1, -1], max: [5, 5, 4]}
human: {position: [2, 2, 1], quaternion: [1, 0, 0, 0]}
