0.6::edge(a, b). 0.5::edge(b, c). 0.7::edge(c, a). 0.4::edge(c, d). 0.3::edge(d, b). 0.8::edge(b, a).
path(X, Y) :- edge(X, Y).
path(X, Y) :- edge(X, Z), path(Z, Y).
query(path(a, d)). query(path(a, a)). query(path(d, X)).
p :- q. q :- p. q :- edge(a, b).
query(p).
0.3::s1. 0.4::s2.
x :- y. y :- x. x :- s1. y :- s2.
query(x). query(y).
