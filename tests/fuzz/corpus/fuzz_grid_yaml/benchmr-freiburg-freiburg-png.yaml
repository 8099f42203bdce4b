# Written for hppm's tests: the same map as freiburg.yaml, read from the original 16-bit RGB
# PNG (R = G = B) instead of the converted PGM. See ../SOURCES.md.
image: freiburg.png
mode: trinary
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.5
free_thresh: 0.05
