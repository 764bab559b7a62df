obj(cup). obj(plate).
0.33::is_in(X,counter); 0.33::is_in(X,table); 0.33::is_in(X,bench) :- obj(X).
0.5::a; 0.5::b :- q(X).
q(1). q(2).
both :- is_in(cup,table), is_in(plate,table).
query(is_in(cup,X)). query(a). query(b). query(both).
