v(add, X) :- X is 3 + 4.
v(sub, X) :- X is 3 - 4.
v(mul, X) :- X is 3 * 4.
v(div, X) :- X is 7 / 2.
v(div2, X) :- X is 4 / 2.
v(idiv, X) :- X is 7 // 2.
v(idivneg, X) :- X is -7 // 2.
v(mod, X) :- X is -7 mod 3.
v(pow, X) :- X is 2 ** 10.
v(powf, X) :- X is 2.0 ** 0.5.
v(caret, X) :- X is 3 ^ 2.
v(exp, X) :- X is exp(1).
v(log, X) :- X is log(10).
v(sqrt, X) :- X is sqrt(2).
v(abs, X) :- X is abs(-5).
v(min, X) :- X is min(3, 2.5).
v(max, X) :- X is max(3, 2.5).
v(sin, X) :- X is sin(pi / 6).
v(cos, X) :- X is cos(0).
v(pi, X) :- X is pi.
v(float, X) :- X is 0.1 + 0.2.
v(nested, X) :- X is (1 + 2) * 3 - 4 / 2.
v(neg, X) :- X is -(3).
query(v(_, _)).
P::t(X) :- v(cos, C), v(div, D), X = C, P is C / D.
query(t(X)).
