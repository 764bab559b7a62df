% More of library(lists): nextto, same_length, proper_length, delete.
:- use_module(library(lists)).
0.3::c(a). 0.6::c(b).
n(X, Y) :- nextto(X, Y, [a, b, c, b]).
s(L) :- c(X), same_length([X, y], L), L = [X, X].
p(N) :- c(X), proper_length([X, X, z], N).
d(R) :- c(X), delete([a, b, a, c, b], X, R).
query(n(X, Y)). query(s(L)). query(p(N)). query(d(R)).
