r(1,a). r(1,b). r(2,c).
0.3::h(X) :- r(X,Y).
0.4::g :- r(1,_).
0.7::k(X) :- r(X,_), h(X).
query(h(1)). query(h(2)). query(g). query(k(X)).
