0.5::a.
b :- true, a.
c :- fail.
c :- a, fail.
d :- false ; a.
e :- (a ; fail), true.
query(b). query(c). query(d). query(e).
