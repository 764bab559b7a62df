% Issue #19: non-ground rule heads, `A = unknown` in a body and `==` tests. ProbLog keeps the
% answers of each call apart, so fill(unknown,unknown) is 0.1 * 0.8 here (not 1).
0.1::p1. 0.8::p2.
p(A,B) :- p1, A = unknown.
p(A,B) :- p2, B = unknown.
fill(A,B) :- A == unknown, B == unknown.
fill(A,B) :- p(A,B), fill(A,B).
g :- fill(unknown,unknown).
query(fill(A,B)).
query(g).
