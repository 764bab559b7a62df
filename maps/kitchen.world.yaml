# The kitchen of paper A's apartment in 3D, for rgbd_sim (core/rgbdsim): the layout's walls, doors, furniture and
# obstacles extruded to these heights, and the two objects of paper A's experiments, cereal and coke, on Table 1
# and Table 2 (rgbd_sim's ~placements parameter and its move_object service move them per run).
# Sizes in metres, colours RGB; objects stand on the named furniture, `offset` from its centre in the map's x, y,
# `yaw` turning their front (a box's +x face, which carries its texture) counter-clockwise from the map's +x.
layout: kitchen.layout.yaml
walls: {height: 2.4, colour: [225, 220, 205]}
doors: {height: 2.0, colour: [125, 85, 50]}
floor_colour: [150, 140, 125]
furniture:
  - {name: table_1, height: 0.75, colour: [160, 110, 65]}
  - {name: table_2, height: 0.72, colour: [120, 80, 50]}
  - {name: counter, height: 0.9, colour: [95, 100, 110]}
  - {name: bench, height: 0.45, colour: [70, 90, 60]}
obstacles:
  - {height: 1.8, colour: [240, 240, 240]}   # the fridge
objects:
  # A cereal box, 19 x 7 x 27 cm, its printed front towards the table's south viewpoint.
  - name: cereal
    shape: {type: box, size: [0.07, 0.19, 0.27]}
    colour: [230, 160, 30]
    texture: cereal_front
    furniture: table_1
    yaw: -1.5708
  # A red soda can (33 cl), silver ends, its label around the side.
  - name: coke
    shape: {type: cylinder, radius: 0.033, height: 0.122}
    colour: [190, 190, 196]
    texture: soda_label
    furniture: table_2
