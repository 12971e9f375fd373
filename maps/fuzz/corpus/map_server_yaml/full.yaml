image: map.pgm
resolution: 0.05
origin: [-15.1, -25.0, 3.14]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
