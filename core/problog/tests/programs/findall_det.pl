% findall/3 over deterministic facts and built-ins: one certain list.
edge(a, b). edge(a, c). edge(b, c).
out(X, L) :- findall(Y, edge(X, Y), L).
query(out(a, L)). query(out(c, L)).
nums(L) :- findall(X-Y, (between(1, 3, X), Y is X * X), L).
query(nums(L)).
one(L) :- findall(x, true, L).
query(one(L)).
empty(L) :- findall(X, fail, L).
query(empty(L)).
0.5::flip.
both(L) :- findall(E, edge(a, E), L), flip.
query(both(L)).
