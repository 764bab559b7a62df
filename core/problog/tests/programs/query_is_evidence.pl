0.3::a. 0.6::b.
c :- a ; b.
evidence(c, true).
evidence(b, false).
query(a). query(b). query(c).
