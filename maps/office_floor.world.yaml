# Paper B's department floor (maps/office_floor.layout.yaml) in 3D, for rgbd_sim (core/rgbdsim): walls and doors
# extruded, each desk, lab bench and table at its height, and the two textured objects of the kitchen world placed
# on a lab table and a desk (rgbd_sim's ~placements parameter and move_object service move them).
# Sizes in metres, colours RGB; the format is described in core/rgbdsim/src/world.rs.
layout: office_floor.layout.yaml
walls: {height: 2.6, colour: [215, 215, 205]}
doors: {height: 2.0, colour: [125, 85, 50]}
floor_colour: [120, 125, 130]
furniture:
  - {name: desk_office_1, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_2, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_3, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_4, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_5, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_6, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_7, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_8, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_9, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_10, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_11, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_12, height: 0.74, colour: [150, 120, 90]}
  - {name: desk_office_13, height: 0.74, colour: [150, 120, 90]}
  - {name: bench_lab_1, height: 0.9, colour: [110, 115, 125]}
  - {name: table_lab_1, height: 0.75, colour: [160, 110, 65]}
  - {name: bench_lab_2, height: 0.9, colour: [110, 115, 125]}
  - {name: table_lab_2, height: 0.75, colour: [160, 110, 65]}
  - {name: bench_lab_3, height: 0.9, colour: [110, 115, 125]}
  - {name: table_lab_3, height: 0.75, colour: [160, 110, 65]}
  - {name: conference_table, height: 0.75, colour: [160, 110, 65]}
objects:
  - name: cereal
    shape: {type: box, size: [0.07, 0.19, 0.27]}
    colour: [230, 160, 30]
    texture: cereal_front
    furniture: table_lab_1
    yaw: -1.5708
  - name: coke
    shape: {type: cylinder, radius: 0.033, height: 0.122}
    colour: [190, 190, 196]
    texture: soda_label
    furniture: desk_office_3
