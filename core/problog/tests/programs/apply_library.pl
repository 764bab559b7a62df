% ProbLog's library(apply): maplist/2..5, foldl/4..6, include, exclude, partition, convlist, scanl.
:- use_module(library(apply)).
:- use_module(library(lists)).
0.6::good(1). 0.3::good(2). 0.9::good(3).
double(X, Y) :- Y is 2 * X.
add(X, A, B) :- B is A + X.
add3(X, Y, A, B) :- B is A + X * Y.
cmp(P, X, O) :- X < P, O = (<).
cmp(P, X, O) :- X =:= P, O = (=).
cmp(P, X, O) :- X > P, O = (>).
half(X, Y) :- 0 =:= X mod 2, Y is X // 2.
sum3(A, B, C, D) :- D is A + B + C.
q(maplist2, yes) :- maplist(good, [1, 3]).
q(maplist3, L) :- maplist(double, [1, 2, 3], L).
q(maplist4, L) :- maplist(plus, [1, 2], [10, 20], L).
q(maplist5, L) :- maplist(sum3, [1, 2], [10, 20], [100, 200], L).
q(foldl4, S) :- foldl(add, [1, 2, 3], 0, S).
q(foldl5, S) :- foldl(add3, [1, 2], [3, 4], 0, S).
q(foldl6, S) :- foldl(sum3, [1, 2], [3, 4], 0, S).
q(include, L) :- include(good, [1, 2, 3], L).
q(exclude, L) :- exclude(good, [1, 2, 3], L).
q(partition4, I-E) :- partition(good, [1, 2], I, E).
q(partition5, L-E-G) :- partition(cmp(2), [1, 2, 3, 2], L, E, G).
q(convlist, L) :- convlist(half, [1, 2, 3, 4], L).
q(scanl, L) :- scanl(add, [1, 2, 3], 0, L).
q(foldl_noinit, S) :- foldl_noinit(add, [1, 2, 3], S).
query(q(_, _)).
