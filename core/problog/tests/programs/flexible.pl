weight(a, 0.2). weight(b, 0.9).
P::w(X) :- weight(X, P).
n(1). n(2). n(3).
P::f(X) :- n(X), P is X / 4.
P::g(X); Q::h(X) :- n(X), P is 0.1 * X, Q is 0.5 - P.
P::seen(X) :- f(X), P is 0.6 + 0.1 * exp(-(X - 1) / 10).
query(w(X)). query(f(X)). query(g(X)). query(h(X)). query(seen(X)).
