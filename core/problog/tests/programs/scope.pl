% library(scope): Scope:Goal, scoped probabilistic facts and rules, conjunctions, lists of
% scopes, and goals outside any scope (try_call/1: an unknown one fails).
:- use_module(library(scope)).
0.5::s1:a. s1:b :- s1:a. s2:a. 0.3::s2:c.
0.4::s3:(0.5::d).
g.
s2:e :- s1:b, \+ s2:c.
query(s1:b). query(s2:a). query(s1:a). query([s1, s2]:a). query(s1:(a, b)). query(s2:c).
query(s1:g). query(s2:e). query([s1, s3]:c). query(s4:x).
t(S) :- member(S, [s1, s2]), S:a.
query(t(S)).
tc(X) :- try_call(member(X, [1, 2])).
tc(none) :- try_call(undefined_predicate).
tc(var) :- try_call(_).
query(tc(X)).
