image: ../ros/pattern_p2.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
occupied_thresh: nan
free_thresh: 0.196
negate: 0
