sodacan(coke).                cereal_box(cereal).
volume(coke, 6.60).           volume(cereal, 16.60).
mobility(coke, 1).            mobility(cereal, 1).

movable_object(X) :- cereal_box(X).
movable_object(X) :- sodacan(X).
object(X) :- movable_object(X).
immovable_object(X) :- table(X).
occlusion(X,Y) :- volume(X,VX), volume(Y,VY), VX>VY.

0.33::is_in(X,counter) ; 0.33::is_in(X,table) ; 0.33::is_in(X,bench) :- object(X).
P::seen(X,Y,T1,T2) :- is_in(X,Y), mobility(X,M), P is 0.6+0.1*exp(-(T1-T2)/(10*M)).
P::seen(X,Y,T1,T2) :- \+is_in(X,Y), mobility(X,M), P is 0.3-0.1*exp(-(T1-T2)/(10*M)).
evidence(seen(coke,table,10,5), true).
query(is_in(coke,X)).
query(is_in(cereal,X)).
query(occlusion(X,Y)).
