:- use_module(library(cut)).
0.4::r(1, a, b).
0.5::r(2, a, c).
0.6::r(3, b, c).
r(10, a, d).
0.7::r(9, a, e).
q1(A,B) :- cut(r(A,B)).
q2(X) :- cut(r(a,X)).
q3(X) :- cut(r(X,c)).
q4(X, I) :- cut(r(a,X), I).
q5(X) :- cut(r(a,X), 2).
query(q1(A,B)). query(q2(X)). query(q3(X)). query(q4(X,I)). query(q5(X)).
