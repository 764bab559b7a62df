% `:- unknown(fail).`: calls to predicates without clauses fail.
:- unknown(fail).
0.3::p. 0.6::q.
r :- p, missing.
r :- q.
s :- \+ missing(1), p.
query(r). query(s). query(missing).
