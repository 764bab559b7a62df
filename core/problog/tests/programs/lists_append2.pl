% append/2 of ProbLog's library(lists) (alone: with prefix/2 in the same program ProbLog 2.3.0
% does not finish within a minute).
:- use_module(library(lists)).
q(L) :- append([[1], [2, 3], []], L).
query(q(L)).
0.4::x. 0.5::y.
r(L) :- x, append([[a], [b]], L).
r(L) :- y, append([[c]], L).
query(r(L)).
