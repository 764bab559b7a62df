% library(cut) reached through call/N and a variable goal, as ProbLog calls cut/1,2 there too.
:- use_module(library(cut)).
0.5::r(2, a). r(1, b) :- q. 0.3::q. r(3, c). 0.7::r(3, d).
p(X) :- call(cut(r(X))).
p2(X, I) :- G = cut(r(X), I), call(G).
p3(X) :- call(cut, r(X), 3).
query(p(X)). query(p2(X, I)). query(p3(X)).
