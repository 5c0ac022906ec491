# ROS map_server map: the 4x2 test pattern, trinary mode.
image: pattern_p2.pgm
resolution: 0.05
origin: [-1.5, 2.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
