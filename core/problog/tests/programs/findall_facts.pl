% findall/3 over probabilistic facts: one list per subset of the uncertain proofs.
0.3::a(1). 0.4::a(2). a(3). 0.5::a(4).
q(L) :- findall(X, a(X), L).
query(q(L)).
count(N) :- findall(X, a(X), L), length(L, N).
query(count(N)).
total(S) :- findall(X, a(X), L), sum_list(L, S).
query(total(S)).
big(L) :- findall(Y, (a(X), X > 1, Y is X * 10), L).
query(big(L)).
:- use_module(library(lists)).
