image: pattern_rgba8.png
mode: scale
resolution: 0.5
origin: [0, 0, 0]
unknown_key_ros_ignores: 42
