:- consult('main.pl').
:- consult(other).
z :- y.
0.5::z.
