% line comment
/* block
   comment */
0.5::'Quoted Atom'. /* inline */ 0.25::likes('Ann', "tea").
0.5::f('hello').
query('Quoted Atom'). % trailing comment
query(likes(X, Y)).
query(f(X)).
