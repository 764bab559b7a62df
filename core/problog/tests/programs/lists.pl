:- use_module(library(lists)).
0.5::ok(a). 0.2::ok(b). 0.9::ok(c).
in(X) :- member(X, [a, b, c]), ok(X).
split(X, Y) :- append(X, Y, [1, 2, 3]).
len(N) :- length([a, b, c, d], N).
mk(L) :- length(L, 2), L = [x, y].
rev(R) :- reverse([1, 2, 3], R).
nth(E) :- nth0(1, [p, q, r], E).
nth1e(E) :- nth1(1, [p, q, r], E).
sum(S) :- sum_list([1, 2, 3.5], S).
last_is(X) :- last([a, b, c], X).
sel(X, R) :- select(X, [a, b], R).
all_ok :- ok(a), ok(c).
query(in(X)). query(split(X, Y)). query(len(N)). query(mk(L)). query(rev(R)).
query(nth(E)). query(nth1e(E)). query(sum(S)). query(last_is(X)). query(sel(X, R)). query(all_ok).
