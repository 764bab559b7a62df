% Issue #19, variants: a ground call evaluated first keeps its own answer (1); a non-ground call
% evaluated later replaces the cached answer of fill(unknown,unknown), as ProbLog's cache does.
0.1::p1. 0.8::p2.
p(A,B) :- p1, A = unknown.
p(A,B) :- p2, B = unknown.
fill(A,B) :- A == unknown, B == unknown.
fill(A,B) :- p(A,B), fill(A,B).
h :- fill(X,Y).
k(X) :- fill(unknown,X).
query(fill(unknown,unknown)).
query(h).
query(k(X)).
