% library(aggregate): aggregate/5 over all/3 and enum_groups/4, with sum, avg, min, max.
:- use_module(library(aggregate)).
0.5::a(g1, 1). 0.4::a(g1, 2). 0.3::a(g2, 5). a(g2, 1).
0.6::w(g1). w(g2).
v(G, X) :- a(G, X), w(G).
v(g3, 7) :- w(g1).
s(G, R) :- aggregate(sum, X, G, v(G, X), (G, R)).
m(G, R) :- aggregate(max, X, G, a(G, X), (G, R)).
n(G, R) :- aggregate(min, X, G, a(G, X), (G, R)).
avg(P) :- aggregate(avg, X, G, v(G, X), P).
total(T) :- aggregate(sum, X, all, a(_, X), (all, T)).
query(s(G, R)). query(m(G, R)). query(n(G, R)). query(avg(P)). query(total(T)).
groups(G, L) :- enum_groups([x, y, x, z], [1, 2, 3, 4], G, L).
query(groups(G, L)).
