# A map_server yaml in block style, with the quoting and comments yaml allows.
image: 'pattern_p5.pgm'   # single-quoted
"mode": "trinary"
resolution: 0.05
origin:
  - -10.0   # x
  - +2.5    # y
  - 0.0     # yaw

negate: false
occupied_thresh: 0.65
free_thresh: 0.196
