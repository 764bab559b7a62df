0.3::p(a, 1). 0.4::p(b, 2). 0.5::p(c, 3).
q(X) :- p(X, _).
r(X, Y) :- p(X, Y), Y > 1.
query(q(X)). query(r(X, Y)). query(p(_, 2)). query(q(zz)).
