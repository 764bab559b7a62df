% aggregate_all/3 (like findall/4, msort/2, sort/4) is not in ProbLog 2.3.0: an unknown predicate.
0.5::a(1). 0.4::a(2).
s(S) :- aggregate_all(sum(X), a(X), S).
query(s(S)).
