# Synthetic office floor plan: scripts/make_office_map.py office --width 1132 --height 1217 --seed 1
image: office.png
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
