0.1::bit(X) :- between(1, 4, X).
count(N) :- between(1, 3, N), bit(N).
query(bit(X)). query(count(2)).
k(X) :- between(1, 3, X), X mod 2 =:= 1.
query(k(X)).
