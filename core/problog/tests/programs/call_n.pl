% call/1..8, variable goals, cycles through call/N.
0.5::a. 0.4::b(1). 0.7::b(2).
p(G) :- G.
q :- p(a).
query(q).
r(X) :- call(b, X).
query(r(X)).
s(X) :- call(between(1, 3), X).
query(s(X)).
t :- call(\+ a).
query(t).
u(Z) :- call(plus(1), 2, Z).
query(u(Z)).
f(A, B, C, D, E, F, G) :- G is A + B + C + D + E + F.
v(G) :- call(f, 1, 2, 3, 4, 5, 6, G).
query(v(G)).
w(G) :- call(f(1, 2, 3), 4, 5, 6, G).
query(w(G)).
0.5::e(1, 2). 0.5::e(2, 1). 0.6::e(2, 3).
path(X, Y) :- e(X, Y).
path(X, Y) :- e(X, Z), call(path, Z, Y).
query(path(1, 1)). query(path(1, 3)). query(path(2, 2)).
% once/1 is call/1 in ProbLog 2.3.0: both answers.
o(X) :- once(b(X)).
query(o(X)).
