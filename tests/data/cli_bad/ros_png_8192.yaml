image: png_8192_white.png
resolution: 0.05
origin: [0.0, 0.0, 0.0]
