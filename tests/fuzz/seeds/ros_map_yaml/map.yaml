image: map.pgm
resolution: 0.050000
origin: [-12.5, -7.25, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
