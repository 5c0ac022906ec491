image: "pattern_p5.pgm"   # quoted, with a trailing comment
resolution: 0.1
origin: [0.0, 0.0, 0.0]
negate: 1
