image: ../ros/pattern_p2.pgm
resolution: 1e-400
origin: [0.0, 0.0, 0.0]
