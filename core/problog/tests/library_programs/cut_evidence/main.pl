:- use_module(library(cut)).
0.3::a. 0.6::b.
s(1, x) :- a.
s(2, y) :- b.
s(3, z).
0.2::s(3, w).
t(X) :- cut(s(X)).
query(t(X)).
evidence(b, true).
