base: &base
  resolution: 0.05
  origin: [0.0, 0.0, 0.0]
image: ../ros/pattern_p2.pgm
<<: *base
