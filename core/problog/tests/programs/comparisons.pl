n(1). n(2). n(3). n(2.0).
lt(X) :- n(X), X < 2.
gt(X) :- n(X), X > 2.
le(X) :- n(X), X =< 2.
ge(X) :- n(X), X >= 2.
eq(X) :- n(X), X =:= 2.
ne(X) :- n(X), X =\= 2.
un(X) :- n(X), X = 2.
nun(X) :- n(X), X \= 2.
same(X) :- n(X), X == 2.0.
nsame(X) :- n(X), X \== 2.
s(f(A, b)) :- A = a.
query(lt(X)). query(gt(X)). query(le(X)). query(ge(X)). query(eq(X)). query(ne(X)).
query(un(X)). query(nun(X)). query(same(X)). query(nsame(X)). query(s(X)).
