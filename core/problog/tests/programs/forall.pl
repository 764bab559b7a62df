% forall/2 as \+ (call(A), \+ call(B)).
:- use_module(library(lists)).
0.4::a(1). 0.3::a(2). 0.8::b(1). 0.6::b(2).
t :- forall(a(X), X > 1).
query(t).
u(L) :- forall(member(X, L), b(X)).
query(u([1, 2])). query(u([])).
v :- forall(a(X), b(X)).
query(v).
evidence(a(2)).
