% Queries defined by rules, and negated queries.
0.3::p(a). 0.4::p(b). 0.2::p(d).
a(a). a(b). a(c).
query(p(X)) :- a(X).
query(\+p(X)).
query(\+p(zz)).
query(not(p(a))).
