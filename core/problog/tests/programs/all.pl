% all/3 and all_or_none/3: one list per set of the goal's answers (not its proofs), answers in
% the order their first proofs are found; all/3 has no empty list.
0.5::a(1). 0.5::a(2). 0.5::b(3). 0.5::c(1). d(4).
p(X) :- a(X), c(X).
p(X) :- b(X).
p(X) :- a(X).
p(X) :- d(X).
q(L) :- all(X, p(X), L).
query(q(L)).
r(L) :- all_or_none(X, (a(X) ; b(X)), L).
query(r(L)).
s(N) :- all(X-Y, (a(X), \+ c(X), Y is X + 1), L), length(L, N).
query(s(N)).
none(L) :- all(X, fail, L).
query(none(L)).
