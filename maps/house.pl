% Semantic map of a house with four rooms off one hall (beyond paper A: its §V "a house with several
% divisions"). Same structure as maps/kitchen.pl: rooms, places (immovable objects) in rooms, waypoints (an
% entrance per room plus two opposite waypoints per place), the objects sought, a prior over their locations
% that depends on the object's type, and the shared objects and perception model of maps/objects.pl. The robot starts in the hall;
% hall_distance(Room, D) is the walk from the hall to the room's entrance (metres).

% ---- rooms and places ----
room(kitchen).
room(living_room).
room(office).
room(bedroom).
hall_distance(kitchen, 4.0).
hall_distance(living_room, 6.0).
hall_distance(office, 9.0).
hall_distance(bedroom, 12.0).
table(table_1).
table(table_2).
table(coffee_table).
shelf(bookshelf).
desk(desk).
cabinet(filing_cabinet).
nightstand(nightstand).
dresser(dresser).
in_room(table_1, kitchen).
in_room(table_2, kitchen).
in_room(coffee_table, living_room).
in_room(bookshelf, living_room).
in_room(desk, office).
in_room(filing_cabinet, office).
in_room(nightstand, bedroom).
in_room(dresser, bedroom).

% ---- waypoints: an entrance per room, two opposite viewpoints per place ----
waypoint(kitchen_entrance, kitchen).
waypoint(table_1_south, kitchen).
waypoint(table_1_north, kitchen).
waypoint(table_2_west, kitchen).
waypoint(table_2_east, kitchen).
waypoint(living_room_entrance, living_room).
waypoint(coffee_table_west, living_room).
waypoint(coffee_table_east, living_room).
waypoint(bookshelf_left, living_room).
waypoint(bookshelf_right, living_room).
waypoint(office_entrance, office).
waypoint(desk_front, office).
waypoint(desk_back, office).
waypoint(filing_cabinet_left, office).
waypoint(filing_cabinet_right, office).
waypoint(bedroom_entrance, bedroom).
waypoint(nightstand_left, bedroom).
waypoint(nightstand_right, bedroom).
waypoint(dresser_left, bedroom).
waypoint(dresser_right, bedroom).
entrance(kitchen_entrance, kitchen).
entrance(living_room_entrance, living_room).
entrance(office_entrance, office).
entrance(bedroom_entrance, bedroom).
views(table_1_south, table_1).
views(table_1_north, table_1).
views(table_2_west, table_2).
views(table_2_east, table_2).
views(coffee_table_west, coffee_table).
views(coffee_table_east, coffee_table).
views(bookshelf_left, bookshelf).
views(bookshelf_right, bookshelf).
views(desk_front, desk).
views(desk_back, desk).
views(filing_cabinet_left, filing_cabinet).
views(filing_cabinet_right, filing_cabinet).
views(nightstand_left, nightstand).
views(nightstand_right, nightstand).
views(dresser_left, dresser).
views(dresser_right, dresser).

% ---- the places' types ----
immovable_object(X) :- table(X).
immovable_object(X) :- shelf(X).
immovable_object(X) :- desk(X).
immovable_object(X) :- cabinet(X).
immovable_object(X) :- nightstand(X).
immovable_object(X) :- dresser(X).

% ---- the objects sought, the perception model, seen/4 and located/3 (shared with maps/kitchen.pl) ----
:- consult('objects.pl').

% ---- prior by object type; the rest (0.1) is "not in the house" ----
0.30::is_in(X,table_1) ; 0.30::is_in(X,table_2) ; 0.06::is_in(X,coffee_table) ; 0.06::is_in(X,bookshelf) ;
  0.06::is_in(X,desk) ; 0.06::is_in(X,filing_cabinet) ; 0.03::is_in(X,nightstand) ; 0.03::is_in(X,dresser) :- cereal_box(X).
0.12::is_in(X,table_1) ; 0.12::is_in(X,table_2) ; 0.22::is_in(X,coffee_table) ; 0.04::is_in(X,bookshelf) ;
  0.22::is_in(X,desk) ; 0.04::is_in(X,filing_cabinet) ; 0.10::is_in(X,nightstand) ; 0.04::is_in(X,dresser) :- sodacan(X).

% ---- the whole house is a scope too (the flat model's): every place is in it ----
scope(house).
in_room(P, house) :- place(P).
