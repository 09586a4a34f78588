# Semantic classes (docs/architecture.md, Conventions). Ids are 0..K-1 in order; colours are RGB
# 0-255 and are used for label images, map pictures and exported maps.
classes:
  - {id: 0, name: sky,         colour: [135, 206, 235]}
  - {id: 1, name: floor,       colour: [128, 128, 128]}
  - {id: 2, name: vessel,      colour: [220, 40, 40]}
  - {id: 3, name: harbor_wall, colour: [60, 180, 60]}
  - {id: 4, name: unknown,     colour: [230, 200, 0]}   # containers, cranes, clutter
