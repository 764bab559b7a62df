% ProbLog's call/N does not take a conjunction: an unknown predicate ,/2.
0.5::a. 0.5::b.
s :- call((a, b)).
query(s).
