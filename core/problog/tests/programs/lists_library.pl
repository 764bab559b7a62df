% The rest of ProbLog's library(lists), against its own definitions.
:- use_module(library(lists)).
0.5::p(1). 0.5::p(2).
q(memberchk, X) :- memberchk(X, [c, a, b]).
q(memberchk2, Y) :- memberchk(f(Y), [g(1), f(2), f(3)]).
q(prefix, P) :- prefix(P, [1, 2]).
q(selectchk, R) :- selectchk(b, [a, b, c, b], R).
q(select4, R) :- select(b, [a, b, c], x, R).
q(selectchk4, R) :- selectchk(b, [a, b, b], x, R).
q(nth0_4, X-R) :- nth0(1, [a, b, c], X, R).
q(nth1_4, X-R) :- nth1(3, [a, b, c], X, R).
q(last, X) :- last([1, 2, 3], X).
q(flatten, F) :- flatten([1, [2, [3, 4], []], 5], F).
q(is_set, yes) :- is_set([a, b]).
q(is_set_dup, yes) :- is_set([a, b, a]).
q(intersection, I) :- intersection([a, b, c, d], [d, b, e], I).
q(union, U) :- union([a, b], [b, c], U).
q(subset, yes) :- subset([a, c], [a, b, c]).
q(subtract, S) :- subtract([a, b, c, a], [a], S).
q(max_list, M) :- max_list([1, 3.0, 3, 2], M).
q(min_list, M) :- min_list([2, 1, 1.0, 4], M).
q(numlist, L) :- numlist(3, 5, L).
q(numlist_empty, L) :- numlist(3, 2, L).
q(permutation, P) :- permutation([1, 2, 3], P).
q(reverse, R) :- reverse([1, 2, 3], R).
q(delete, R) :- delete([a, b, a, c], a, R).
q(sum_list, S) :- sum_list([1, 2.5, 3], S).
q(same_length, L) :- same_length([a, b], L).
q(prob_member, X) :- member(X, [1, 2, 3]), p(X).
query(q(_, _)).
