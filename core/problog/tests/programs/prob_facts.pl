0.3::rain.
0.6::sprinkler.
0.5::p(a). 0.5::p(a).
wet :- rain.
wet :- sprinkler.
query(wet). query(rain). query(p(a)).
