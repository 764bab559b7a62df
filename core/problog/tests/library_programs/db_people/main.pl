% library(db) csv_load/2: text, integer and float columns; calls with quoted and unquoted atoms,
% integers against a float column and floats against an integer one (which fail, as in ProbLog).
:- use_module(library(db)).
:- csv_load('people.csv', person).
0.5::likes(X) :- person(X, _, _).
q1(N, A) :- person(N, A, _).
q2(S) :- person('bob', _, S).
q3(S) :- person(bob, _, S).
q4(N) :- person(N, 30, _).
q5(N) :- person(N, 30.0, _).
q6(N) :- person(N, _, 2.0).
q7(N) :- person(N, _, 2).
query(q1(N,A)). query(q2(S)). query(q3(S)). query(q4(N)). query(q5(N)). query(q6(N)). query(q7(N)). query(likes(X)).
