object(coke). object(cereal). object(cup).
mobility(coke, 1). mobility(cereal, 2). mobility(cup, 1).
0.3::is_in(X, kitchen_table); 0.3::is_in(X, counter); 0.2::is_in(X, shelf) :- object(X).
P::seen(X, Y, T1, T2) :- is_in(X, Y), mobility(X, M), P is 0.6 + 0.1 * exp(-(T1 - T2) / (10 * M)).
P::seen(X, Y, T1, T2) :- \+ is_in(X, Y), mobility(X, M), P is 0.3 - 0.1 * exp(-(T1 - T2) / (10 * M)).
evidence(seen(coke, counter, 10, 5), true).
evidence(seen(coke, counter, 20, 10), true).
evidence(seen(cereal, shelf, 12, 0), false).
evidence(seen(cup, counter, 3, 1), true).
evidence(seen(cup, kitchen_table, 4, 3), false).
query(is_in(X, Y)).
