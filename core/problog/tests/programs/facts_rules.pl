% deterministic facts and rules
parent(ann, bob). parent(bob, carl). parent(carl, dora).
ancestor(X, Y) :- parent(X, Y).
ancestor(X, Y) :- parent(X, Z), ancestor(Z, Y).
query(ancestor(ann, X)).
query(ancestor(dora, ann)).
