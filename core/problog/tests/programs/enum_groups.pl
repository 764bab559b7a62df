% library(lists)' enum_groups/3 (of pairs) and enum_groups/4 (of two lists): groups first seen first.
:- use_module(library(lists)).
0.5::v(1). 0.5::v(2).
pairs(G, L) :- enum_groups([x-1, y-2, x-3], G, L).
query(pairs(G, L)).
groups(G, L) :- enum_groups([a, b, a], [1, 2], G, L).
query(groups(G, L)).
sums(G, S) :- findall(K-X, (v(X), (K = odd ; K = any)), P), enum_groups(P, G, L), sum_list(L, S).
query(sums(G, S)).
