% consult/1 of a file in a subdirectory, which consults its own sibling (resolved against
% lib/, not against this directory).
:- consult('lib/rules.pl').
0.5::b.
query(a). query(c). query(d(X)).
