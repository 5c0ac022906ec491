image: ../ros/pattern_p2.pgm
Resolution: 0.05
origin: [0.0, 0.0, 0.0]
