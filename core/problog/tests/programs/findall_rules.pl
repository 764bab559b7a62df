% findall/3 over rules, disjunctions and negation: one element per proof (an answer with two
% proofs is listed twice), in the order of the proofs' newest nodes in ProbLog's own formula.
:- use_module(library(lists)).
0.5::a(1). 0.5::a(2). 0.5::b(3). 0.5::c(1). d(2).
0.3::e(1); 0.6::e(2).
p(X) :- a(X), c(X).
p(X) :- b(X).
p(X) :- a(X), \+ c(X).
p(X) :- d(X), X > 1.
q(L) :- findall(X, p(X), L).
query(q(L)).
r(L) :- findall(X-Y, ((a(X) ; b(X)), (Y = 1 ; Y = 2)), L).
query(r(L)).
s(L) :- findall(X, (a(X), \+ b(X)), L).
query(s(L)).
t(N) :- findall(X, (p(X) ; e(X)), L), length(L, N).
query(t(N)).
u(S) :- findall(X, (e(X), \+ p(X)), L), sum_list(L, S).
query(u(S)).
