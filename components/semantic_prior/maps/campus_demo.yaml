image: campus_demo.png
resolution: 0.4
origin: [0, 0, 0]
classes:
  0: pedestrian area
  1: vehicle road
  2: bicycle road
  3: grass
  4: tree foliage
  5: building
  6: entrance
  7: obstacle
  8: parking
  9: sitting area
  10: stairs
  11: shaded area
  12: intersection zone
