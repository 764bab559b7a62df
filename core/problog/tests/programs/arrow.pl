% `<-` is `:-` (ProbLog's Bayesian-network examples), also in annotated disjunctions.
0.5::burglary. 0.3::earthquake.
0.9::alarm <- burglary, earthquake.
0.8::alarm <- burglary, \+earthquake.
0.1::alarm <- \+burglary, earthquake.
0.3::calls(john); 0.5::calls(mary) <- true.
0.7::calls(X) <- alarm, person(X).
person(john). person(mary).
evidence(calls(john)).
query(burglary). query(alarm). query(calls(mary)).
