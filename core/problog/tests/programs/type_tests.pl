% Type tests, succ/2 and plus/3 (non-ground calls keep their own answers).
0.4::v(a). 0.5::v(1). 0.6::v(2.5). 0.7::v(f(x)). 0.8::v([a]).
kind(X, atom) :- v(X), atom(X).
kind(X, atomic) :- v(X), atomic(X).
kind(X, number) :- v(X), number(X).
kind(X, integer) :- v(X), integer(X).
kind(X, float) :- v(X), float(X).
kind(X, compound) :- v(X), compound(X).
kind(X, callable) :- v(X), callable(X).
kind(X, list) :- v(X), is_list(X).
unbound(K) :- atom(Y), K = y.
unbound(K) :- \+ atom(Y), K = n.
next(N) :- v(X), integer(X), succ(X, N).
sum(S) :- v(X), integer(X), plus(X, 2, S).
query(kind(X, K)). query(unbound(K)). query(next(N)). query(sum(S)).
