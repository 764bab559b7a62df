0.2::color(red); 0.3::color(green); 0.5::color(blue).
0.1::die(1); 0.2::die(2); 0.3::die(3).
query(color(X)). query(die(X)).
two_colors :- color(red), color(green).
query(two_colors).
none :- \+ die(1), \+ die(2), \+ die(3).
query(none).
