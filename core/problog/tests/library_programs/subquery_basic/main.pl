% subquery/2,3: ground and non-ground goals, unprovable goals, evidence lists (with \\+), the
% result used as a flexible probability and in a comparison; the program evidence does not apply.
0.3::a. 0.6::b.
c :- a; b.
0.2::d(1). 0.7::d(2).
e :- \+ a.
r1(P) :- subquery(c, P).
r2(X, P) :- subquery(d(X), P).
r3(P) :- subquery(nothere, P).
r4(P) :- subquery(d(3), P).
r5(P) :- subquery(a, P, [c]).
r6(P) :- subquery(c, P, [\+ a]).
r7(P) :- subquery(d(Y), P).
P::f :- subquery(c, P).
g :- subquery(c, P), P > 0.5.
nothere :- fail.
query(r1(P)). query(r2(X,P)). query(r3(P)). query(r4(P)). query(r5(P)). query(r7(P)). query(f). query(g). query(r6(P)).
evidence(a, true).
