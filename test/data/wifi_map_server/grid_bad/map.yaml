image: map.pgm
resolution: fine
origin: [-1.0, 2.0, 0.0]
negate: 0
