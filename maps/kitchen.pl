% Semantic map of the kitchen of the ISR apartment test bed (paper A, Fig. 3 and Fig. 6).
% A ProbLog 2 program: knowledge instances, their types and relations, the prior over object locations and
% the perception model. objsearch reads the room model (places, waypoints, objects) from it, and appends
% the perception results as evidence after each run (see core/roomsearch). The objects sought and the
% perception model are in maps/objects.pl, consulted below.
% Waypoint names follow maps/kitchen.layout.yaml.

% ---- instances: the room, its immovable objects (places) and the robot's waypoints ----
room(kitchen).
table(table_1).
table(table_2).
in_room(table_1, kitchen).
in_room(table_2, kitchen).
% The entrance plus two opposite waypoints around each table; views(W, P): from W the robot sees P.
waypoint(entrance, kitchen).
waypoint(table_1_south, kitchen).
waypoint(table_1_north, kitchen).
waypoint(table_2_west, kitchen).
waypoint(table_2_east, kitchen).
entrance(entrance, kitchen).
views(table_1_south, table_1).
views(table_1_north, table_1).
views(table_2_west, table_2).
views(table_2_east, table_2).

% ---- the places' types ----
immovable_object(X) :- table(X).

% ---- the objects sought, the perception model, seen/4 and located/3 (shared with maps/house.pl) ----
:- consult('objects.pl').

% ---- prior: uniform over the two tables and "not in the kitchen" ----
1/3::is_in(X,table_1) ; 1/3::is_in(X,table_2) :- object(X).
