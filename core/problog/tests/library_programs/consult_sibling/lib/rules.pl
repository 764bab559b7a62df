:- consult(facts).
a :- b, c.
d(X) :- e(X), b.
