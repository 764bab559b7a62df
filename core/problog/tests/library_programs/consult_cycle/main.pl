% A consults B, B consults A again and itself: ProbLog reads each file once.
:- consult(other).
0.4::x.
y :- x.
query(y). query(z).
