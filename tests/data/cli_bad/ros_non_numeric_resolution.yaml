image: ../ros/pattern_p2.pgm
resolution: abc
origin: [0.0, 0.0, 0.0]
