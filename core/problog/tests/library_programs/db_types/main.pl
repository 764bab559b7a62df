% library(db) csv_load/2 feeding probabilistic rules: a float column used as a flexible
% probability, quoted CSV fields (with a comma, a doubled quote), evidence on a derived atom.
:- use_module(library(db)).
:- csv_load('edges.csv', edge).
P::e(X, Y) :- edge(X, Y, P, _).
path(X, Y) :- e(X, Y).
path(X, Y) :- e(X, Z), path(Z, Y).
lab(L) :- edge(a, _, _, L).
w(W) :- edge(_, c, W, _).
query(path(a, X)). query(lab(L)). query(w(W)).
evidence(path(b, d), true).
