% findall/3 over annotated disjunctions and pairs of facts, with evidence.
0.2::colour(r); 0.5::colour(g); 0.3::colour(b).
0.6::size(s). 0.3::size(m).
pairs(L) :- findall(C-S, (colour(C), size(S)), L).
query(pairs(L)).
cs(L) :- findall(C, colour(C), L).
query(cs(L)).
none :- findall(S, size(S), []).
query(none).
evidence(size(m)).
