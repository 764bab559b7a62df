% library(cut) reached through call/N and a variable goal, as ProbLog calls cut/1,2 there too.
:- use_module(library(cut)).
0.5::r(2, a). r(1, b) :- q. 0.3::q. r(3, c). 0.7::r(3, d).
p(X) :- call(cut(r(X))).
p2(X, I) :- G = cut(r(X), I), call(G).
query(p(X)). query(p2(X, I)).
:- use_module(library(lists)).
p4(X) :- findall(Y, (cut(r(Y)), Y \= c), L), member(X, L).
t4 :- X = a, call(cut(r(X))), Y = b, call(cut(r(Y))).
t7 :- \+ call(cut(r(d))).
query(p4(X)). query(t4). query(t7).
