# The kitchen of the ISR apartment test bed (paper A, Fig. 6): Table 1, Table 2 and the entrance, with two
# waypoints on opposite sides of each table. Source of maps/kitchen.{yaml,pgm}; regenerate with
#   objsearch map draw maps/kitchen.layout.yaml --out maps/kitchen.yaml
# Coordinates in metres in the `map` frame; rectangles are [x_min, y_min, x_max, y_max].
resolution: 0.05
bounds: [-0.5, -1.5, 6.5, 5.5]
wall_thickness: 0.1
rooms:
  - {name: kitchen, kind: kitchen, rect: [0.0, 0.0, 6.0, 5.0]}
  - {name: hall, kind: corridor, rect: [0.0, -1.2, 2.5, 0.0]}
doors:
  - {name: entrance_door, rect: [0.6, -0.1, 1.5, 0.1]}
furniture:
  - {name: table_1, kind: table, rect: [1.4, 2.1, 2.6, 2.9]}
  - {name: table_2, kind: table, rect: [4.0, 1.3, 5.0, 2.3]}
  - {name: counter, kind: counter, rect: [0.05, 4.4, 3.0, 4.95]}
  - {name: bench, kind: bench, rect: [5.5, 2.8, 5.95, 4.0]}
obstacles:
  - [5.3, 4.3, 5.95, 4.95]   # fridge
waypoints:
  - {name: entrance, at: [1.05, 0.5], yaw: 1.5708}
  - {name: table_1_south, at: [2.0, 1.6], yaw: 1.5708, views: table_1}
  - {name: table_1_north, at: [2.0, 3.4], yaw: -1.5708, views: table_1}
  - {name: table_2_west, at: [3.5, 1.8], yaw: 0.0, views: table_2}
  - {name: table_2_east, at: [5.5, 1.8], yaw: 3.1416, views: table_2}
