% Semantic map of the kitchen of the ISR apartment test bed (paper A, Fig. 3 and Fig. 6).
% A ProbLog 2 program: knowledge instances, their types and relations, the prior over object locations and
% the perception model. objsearch reads the room model (places, waypoints, objects) from it, and appends
% the perception results as evidence after each run (see core/roomsearch).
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

% ---- the movable objects sought, their volumes and mobility ----
sodacan(coke).
cereal_box(cereal).
volume(coke, 6.60).
volume(cereal, 16.60).
mobility(coke, 1).
mobility(cereal, 1).

% ---- deterministic relations ----
movable_object(X) :- cereal_box(X).
movable_object(X) :- sodacan(X).
object(X) :- movable_object(X).
immovable_object(X) :- table(X).
place(X) :- immovable_object(X).
occlusion(X,Y) :- object(X), object(Y), volume(X,VX), volume(Y,VY), VX>VY.

% ---- perception model (shared with the POMDP-IR controller) ----
% detector(TPstale, TPboost, FPstale, FPdrop): an observation of age A (time since it was made) of an object
% with mobility M counts with P(seen | there, visible) = TPstale + TPboost*exp(-A/(10M)) and
% P(seen | not there, or hidden) = FPstale - FPdrop*exp(-A/(10M)): the paper's 0.6+0.1e^.. / 0.3-0.1e^..
% form, with a sharper fresh detector. Old evidence is weaker.
detector(0.6, 0.35, 0.3, 0.28).
detection(X, A, TP, FP) :- mobility(X,M), detector(TS,TB,FS,FD), E is exp(-A/(10*M)), TP is TS+TB*E, FP is FS-FD*E.
% A smaller object is hidden behind a larger one at the same place with probability
% occlusion_max * (1 - Vsmall/Vlarge), drawn afresh for every view (interpretation, spec/models.md section 2).
occlusion_max(0.2).
occlusion_probability(Z,X,P) :- occlusion(Z,X), occlusion_max(PM), volume(Z,VZ), volume(X,VX), P is PM*(1-VX/VZ).

% ---- prior: uniform over the two tables and "not in the kitchen" ----
1/3::is_in(X,table_1) ; 1/3::is_in(X,table_2) :- object(X).

% ---- observation model: seen(Object, Viewpoint, Now, Time) = what a view from Viewpoint at Time showed ----
P::hides(Z,X,W,T) :- occlusion_probability(Z,X,P).
hidden(X,Y,W,T) :- occlusion(Z,X), is_in(Z,Y), hides(Z,X,W,T).
P::seen(X,W,N,T) :- views(W,Y), is_in(X,Y), \+ hidden(X,Y,W,T), A is N-T, detection(X,A,P,_).
P::seen(X,W,N,T) :- views(W,Y), is_in(X,Y), hidden(X,Y,W,T), A is N-T, detection(X,A,_,P).
P::seen(X,W,N,T) :- views(W,Y), object(X), \+ is_in(X,Y), A is N-T, detection(X,A,_,P).

% ---- where an object is, seen from one room: a place of the room, or none (not in this room) ----
scope(R) :- room(R).
located(X, R, P) :- place(P), in_room(P, R), is_in(X, P).
located(X, R, none) :- object(X), scope(R), \+ in_some_place(X, R).
in_some_place(X, R) :- place(P), in_room(P, R), is_in(X, P).
