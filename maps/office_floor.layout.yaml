# A department floor like paper B's Fig. 8: three labs, a corridor, 13 offices and a conference room, each with a
# door onto the corridor (doors may be closed by a simulator), and a lobby at the west end. Source of
# maps/office_floor.{yaml,pgm}; regenerate with
#   objsearch map draw maps/office_floor.layout.yaml --out maps/office_floor.yaml
# Coordinates in metres in the `map` frame; rectangles are [x_min, y_min, x_max, y_max].
resolution: 0.1
bounds: [-3.5, -0.5, 44.5, 14.5]
wall_thickness: 0.15
rooms:
  - {name: corridor, kind: corridor, rect: [0, 6, 44, 8]}
  - {name: lobby, kind: lobby, rect: [-3, 5, 0, 9]}
  - {name: office_1, kind: office, rect: [0, 8, 4, 14]}
  - {name: office_2, kind: office, rect: [4, 8, 8, 14]}
  - {name: office_3, kind: office, rect: [8, 8, 12, 14]}
  - {name: office_4, kind: office, rect: [12, 8, 16, 14]}
  - {name: office_5, kind: office, rect: [16, 8, 20, 14]}
  - {name: office_6, kind: office, rect: [20, 8, 24, 14]}
  - {name: office_7, kind: office, rect: [24, 8, 28, 14]}
  - {name: office_8, kind: office, rect: [28, 8, 32, 14]}
  - {name: conference_room, kind: conference, rect: [32, 8, 44, 14]}
  - {name: lab_1, kind: lab, rect: [0, 0, 8, 6]}
  - {name: lab_2, kind: lab, rect: [8, 0, 16, 6]}
  - {name: lab_3, kind: lab, rect: [16, 0, 24, 6]}
  - {name: office_9, kind: office, rect: [24, 0, 28, 6]}
  - {name: office_10, kind: office, rect: [28, 0, 32, 6]}
  - {name: office_11, kind: office, rect: [32, 0, 36, 6]}
  - {name: office_12, kind: office, rect: [36, 0, 40, 6]}
  - {name: office_13, kind: office, rect: [40, 0, 44, 6]}
doors:
  - {name: lobby_door, rect: [-0.1, 6.3, 0.1, 7.7]}
  - {name: entrance_door, rect: [-3.1, 6.3, -2.9, 7.7]}
  - {name: office_1_door, rect: [0.5, 7.9, 1.5, 8.1]}
  - {name: office_2_door, rect: [4.5, 7.9, 5.5, 8.1]}
  - {name: office_3_door, rect: [8.5, 7.9, 9.5, 8.1]}
  - {name: office_4_door, rect: [12.5, 7.9, 13.5, 8.1]}
  - {name: office_5_door, rect: [16.5, 7.9, 17.5, 8.1]}
  - {name: office_6_door, rect: [20.5, 7.9, 21.5, 8.1]}
  - {name: office_7_door, rect: [24.5, 7.9, 25.5, 8.1]}
  - {name: office_8_door, rect: [28.5, 7.9, 29.5, 8.1]}
  - {name: conference_room_door_1, rect: [33, 7.9, 34.2, 8.1]}
  - {name: conference_room_door_2, rect: [42, 7.9, 43.2, 8.1]}
  - {name: lab_1_door, rect: [1, 5.9, 2.2, 6.1]}
  - {name: lab_2_door, rect: [9, 5.9, 10.2, 6.1]}
  - {name: lab_3_door, rect: [17, 5.9, 18.2, 6.1]}
  - {name: office_9_door, rect: [26.5, 5.9, 27.5, 6.1]}
  - {name: office_10_door, rect: [30.5, 5.9, 31.5, 6.1]}
  - {name: office_11_door, rect: [34.5, 5.9, 35.5, 6.1]}
  - {name: office_12_door, rect: [38.5, 5.9, 39.5, 6.1]}
  - {name: office_13_door, rect: [42.5, 5.9, 43.5, 6.1]}
furniture:
  - {name: desk_office_1, kind: desk, rect: [0.5, 12.9, 2.5, 13.8]}
  - {name: desk_office_2, kind: desk, rect: [4.5, 12.9, 6.5, 13.8]}
  - {name: desk_office_3, kind: desk, rect: [8.5, 12.9, 10.5, 13.8]}
  - {name: desk_office_4, kind: desk, rect: [12.5, 12.9, 14.5, 13.8]}
  - {name: desk_office_5, kind: desk, rect: [16.5, 12.9, 18.5, 13.8]}
  - {name: desk_office_6, kind: desk, rect: [20.5, 12.9, 22.5, 13.8]}
  - {name: desk_office_7, kind: desk, rect: [24.5, 12.9, 26.5, 13.8]}
  - {name: desk_office_8, kind: desk, rect: [28.5, 12.9, 30.5, 13.8]}
  - {name: desk_office_9, kind: desk, rect: [24.5, 0.2, 26.5, 1.1]}
  - {name: desk_office_10, kind: desk, rect: [28.5, 0.2, 30.5, 1.1]}
  - {name: desk_office_11, kind: desk, rect: [32.5, 0.2, 34.5, 1.1]}
  - {name: desk_office_12, kind: desk, rect: [36.5, 0.2, 38.5, 1.1]}
  - {name: desk_office_13, kind: desk, rect: [40.5, 0.2, 42.5, 1.1]}
  - {name: bench_lab_1, kind: bench, rect: [1, 0.2, 7, 1]}
  - {name: table_lab_1, kind: table, rect: [2.5, 2.5, 5.5, 3.5]}
  - {name: bench_lab_2, kind: bench, rect: [9, 0.2, 15, 1]}
  - {name: table_lab_2, kind: table, rect: [10.5, 2.5, 13.5, 3.5]}
  - {name: bench_lab_3, kind: bench, rect: [17, 0.2, 23, 1]}
  - {name: table_lab_3, kind: table, rect: [18.5, 2.5, 21.5, 3.5]}
  - {name: conference_table, kind: table, rect: [35, 10, 41, 12]}
waypoints:
  - {name: entrance, at: [-1.5, 7.0], yaw: 0.0}
  - {name: office_1_centre, at: [2, 11], yaw: 1.5708, views: desk_office_1}
  - {name: office_2_centre, at: [6, 11], yaw: 1.5708, views: desk_office_2}
  - {name: office_3_centre, at: [10, 11], yaw: 1.5708, views: desk_office_3}
  - {name: office_4_centre, at: [14, 11], yaw: 1.5708, views: desk_office_4}
  - {name: office_5_centre, at: [18, 11], yaw: 1.5708, views: desk_office_5}
  - {name: office_6_centre, at: [22, 11], yaw: 1.5708, views: desk_office_6}
  - {name: office_7_centre, at: [26, 11], yaw: 1.5708, views: desk_office_7}
  - {name: office_8_centre, at: [30, 11], yaw: 1.5708, views: desk_office_8}
  - {name: office_9_centre, at: [26, 3], yaw: -1.5708, views: desk_office_9}
  - {name: office_10_centre, at: [30, 3], yaw: -1.5708, views: desk_office_10}
  - {name: office_11_centre, at: [34, 3], yaw: -1.5708, views: desk_office_11}
  - {name: office_12_centre, at: [38, 3], yaw: -1.5708, views: desk_office_12}
  - {name: office_13_centre, at: [42, 3], yaw: -1.5708, views: desk_office_13}
  - {name: lab_1_north, at: [4, 4.5], yaw: -1.5708, views: table_lab_1}
  - {name: lab_1_south, at: [4, 1.8], yaw: 1.5708, views: table_lab_1}
  - {name: lab_2_north, at: [12, 4.5], yaw: -1.5708, views: table_lab_2}
  - {name: lab_2_south, at: [12, 1.8], yaw: 1.5708, views: table_lab_2}
  - {name: lab_3_north, at: [20, 4.5], yaw: -1.5708, views: table_lab_3}
  - {name: lab_3_south, at: [20, 1.8], yaw: 1.5708, views: table_lab_3}
  - {name: conference_table_south, at: [38, 9.2], yaw: 1.5708, views: conference_table}
  - {name: conference_table_north, at: [38, 12.8], yaw: -1.5708, views: conference_table}
  - {name: corridor_2, at: [2, 7.0], yaw: 0.0}
  - {name: corridor_12, at: [12, 7.0], yaw: 0.0}
  - {name: corridor_22, at: [22, 7.0], yaw: 0.0}
  - {name: corridor_32, at: [32, 7.0], yaw: 0.0}
  - {name: corridor_42, at: [42, 7.0], yaw: 0.0}
