% A cycle through findall/3: ProbLog reports an indirect cycle; we refuse it.
0.5::a(1). 0.5::a(2).
p :- q(L), length(L, N), N > 0.
q(L) :- findall(X, (a(X), p), L).
query(p).
