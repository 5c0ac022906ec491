image: pattern_p5_16bit.pgm
resolution: 0.025
origin: [ 1, -2.5, 0.5 ]
mode: trinary
