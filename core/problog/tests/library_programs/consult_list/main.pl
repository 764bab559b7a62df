% The list notation :- [a, b] consults several files.
:- [part1, 'part2.pl'].
query(p(X)). query(q).
