person(ann). person(bob). person(cat).
friend(ann, bob). friend(bob, cat). friend(cat, ann). friend(bob, ann).
0.3::stress(X) :- person(X).
0.2::influences(X, Y) :- friend(X, Y).
smokes(X) :- stress(X).
smokes(X) :- friend(X, Y), influences(Y, X), smokes(Y).
0.4::asthma(X) :- smokes(X).
evidence(smokes(bob), true).
evidence(asthma(cat), false).
query(smokes(X)). query(asthma(X)).
