# The paper's experiment inside a room: the hexagon (circumradius 0.5 m),
# start and target of paper-hexagon.yaml, and boundary walls 1.4 m beside the
# hexagon (east and west), 1.87 m behind the start side (south) and 1.97 m
# beyond its far side (north). The side sonars see the room walls while the
# robot goes round the hexagon.
name: room-hexagon
arena:
  min: [-1.9, -2.3]              # m: 1.4 m west of the hexagon's west vertex, 1.87 m south of its south face
  max: [1.9, 2.4]                # m: 1.4 m east, 1.97 m north of its north face
