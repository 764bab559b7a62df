% sort/2: ProbLog's standard order (numbers by printed text unless equal in value, floats before
% equal integers), duplicates removed, inside probabilistic rules.
0.4::pick(3). 0.5::pick(10). 0.6::pick(b).
s(L) :- sort([3,1,2,b,a,f(x),1.0,a,g(a,b),f(y),2,10,9,2.5,-1,f(a,b),"s"], L).
t(L) :- pick(X), pick(Y), sort([Y,X,X], L).
u(N) :- sort([c,a,b,a], L), length(L, N).
query(s(L)). query(t(L)). query(u(N)).
