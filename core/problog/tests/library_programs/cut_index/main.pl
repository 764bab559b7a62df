% library(cut) with atom and compound indices (sorted in ProbLog's standard order, not file
% order), rules as indexed clauses, and cut/2 with the index bound and free.
:- use_module(library(cut)).
0.5::rain. 0.3::cold.
w(b, snow) :- rain, cold.
w(a, wet) :- rain.
w(c, dry).
w(f(1), fog) :- cold.
w(10, x) :- cold.
w(9, y).
k(X) :- cut(w(X)).
k2(X, I) :- cut(w(X), I).
k3(X) :- cut(w(X), a).
k4(I) :- cut(w(fog), I).
query(k(X)). query(k2(X, I)). query(k3(X)). query(k4(I)).
