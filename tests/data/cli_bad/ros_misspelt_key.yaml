image: ../ros/pattern_p2.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
ocupied_thresh: 0.6
