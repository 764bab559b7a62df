0.4::a. 0.7::b.
c :- \+ a.
d :- a, \+ b.
e :- \+ c, \+ d.
f :- not(a).
g(X) :- member_of(X), \+ blocked(X).
member_of(x). member_of(y). member_of(z).
0.5::blocked(x). blocked(y).
h :- \+ (a, b).
query(c). query(d). query(e). query(f). query(g(X)). query(h).
