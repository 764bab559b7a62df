% Failed non-ground queries are listed with probability 0, their variables named as ProbLog names
% them; certainly true non-ground answers are listed too.
edge(n1,n2).
path(X,Y) :- edge(X,Y).
t(_, a).
query(path(n0,X)).
query(edge(A,B,C)).
edge(A,B,C) :- fail.
query(t(X,Y)).
