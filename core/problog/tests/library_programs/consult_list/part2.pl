q :- p(1), \+ p(2).
p(3) :- p(1), p(2).
evidence(p(1), true).
