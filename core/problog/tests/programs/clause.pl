% clause/2 of deterministic clauses (ProbLog gives bodies back as it stores them: not/1 as \\+).
0.3::x.
p(1). p(2) :- true. p(3) :- x, p(1). q(a) :- p(1), true.
r(B) :- clause(q(a), B).
query(r(B)).
s(X, B) :- clause(p(X), B).
query(s(X, B)).
t(X) :- clause(p(X), true).
query(t(X)).
u :- clause(p(2), x).
query(u).
n(B) :- clause(neg, B).
neg :- \+ x, (x ; p(1)), 3 is 1 + 2, \+ (p(1), x), not(x).
query(n(B)).

m2 :- fail ; false ; a = a ; call(x) ; once(x) ; findall(1, x, [1]) ; forall(x, x).
n2(B) :- clause(m2, B).
query(n2(B)).
% A probabilistic fact is given back with body true, certainly.
0.4::z(1).
v(X) :- clause(z(X), true).
query(v(X)).
