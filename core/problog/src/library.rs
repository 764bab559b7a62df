//! The Prolog libraries a program can load with `:- use_module(library(NAME))`: the clauses of
//! ProbLog 2.3.0's own `lists.pl`, `apply.pl`, `aggregate.pl` and `scope.pl`, with the same predicate names (helpers too, so
//! that a program defining one of them mixes its clauses with the library's exactly as in ProbLog)
//! and the same clause order (which decides the order of answers). The few predicates those
//! libraries implement in Python or over features this engine refuses are listed in
//! [`Library::refused`]; calling them is refused as "unsupported".

/// A library this engine can load.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Library {
    /// `library(lists)`.
    Lists,
    /// `library(apply)`.
    Apply,
    /// `library(aggregate)`: `aggregate/5` and its aggregation functions (it loads lists and apply).
    Aggregate,
    /// `library(scope)`: `Scope:Goal` (it loads lists).
    Scope,
}

impl Library {
    /// The library called `name`, if supported.
    pub fn named(name: &str) -> Option<Library> {
        match name {
            "lists" => Some(Library::Lists),
            "apply" => Some(Library::Apply),
            "aggregate" => Some(Library::Aggregate),
            "scope" => Some(Library::Scope),
            _ => None,
        }
    }

    /// Its clauses.
    pub fn source(self) -> &'static str {
        match self {
            Library::Lists => LISTS,
            Library::Apply => APPLY,
            Library::Aggregate => AGGREGATE,
            Library::Scope => SCOPE,
        }
    }

    /// The libraries it loads first (ProbLog's `aggregate.pl` imports `enum_groups/4` and `nth0/3`
    /// from lists and `maplist/3` from apply; we load those libraries whole).
    pub fn uses(self) -> &'static [Library] {
        match self {
            Library::Lists | Library::Apply => &[],
            Library::Aggregate => &[Library::Lists, Library::Apply],
            Library::Scope => &[Library::Lists],
        }
    }

    /// Predicates ProbLog's version of the library has that this engine does not define:
    /// name, arity and why.
    pub fn refused(self) -> &'static [(&'static str, usize, &'static str)] {
        match self {
            Library::Lists => &[
                ("max_member", 2, "uses term order (@<)"),
                ("min_member", 2, "uses term order (@<)"),
                ("list_to_set", 2, "uses all/3"),
                ("select_uniform", 4, "uses non-ground probabilistic clauses"),
                (
                    "select_weighted",
                    4,
                    "uses non-ground probabilistic clauses",
                ),
                (
                    "select_weighted",
                    5,
                    "uses non-ground probabilistic clauses",
                ),
                ("groupby", 2, "is not exported"),
                ("sub_list", 5, "is not exported"),
            ],
            Library::Apply | Library::Aggregate | Library::Scope => &[],
        }
    }
}

/// ProbLog 2.3.0's `library(lists)` (its `memberchk/2` walks ground lists in Python; these two
/// clauses give the same single answer, the first element that unifies).
const LISTS: &str = r#"
memberchk(X, [X|_]).
memberchk(X, [Y|T]) :- X \= Y, memberchk(X, T).
member(X, [X|_]).
member(X, [_|T]) :- member(X, T).
select(X, [X|T], T).
select(X, [Y|T], [Y|S]) :- select(X, T, S).
selectchk(X, [X|T], T).
selectchk(X, [Y|T], [Y|S]) :- X \= Y, selectchk(X, T, S).
sum_list(L, S) :- sum_list(L, 0, S).
sum_list([], S, S).
sum_list([X|T], A, S) :- B is A + X, sum_list(T, B, S).
max_list([X|L], S) :- max_list(L, X, S).
max_list([], S, S).
max_list([X|L], M, S) :- M > X, max_list(L, M, S).
max_list([X|L], M, S) :- M =< X, max_list(L, X, S).
min_list([X|L], S) :- min_list(L, X, S).
min_list([], S, S).
min_list([X|L], M, S) :- M < X, min_list(L, M, S).
min_list([X|L], M, S) :- M >= X, min_list(L, X, S).
numlist(Low, Low, [Low]).
numlist(Low, High, [Low|Rest]) :- Low < High, Low1 is Low + 1, numlist(Low1, High, Rest).
unzip([], [], []).
unzip([(X,Y)|T], [X|R], [Y|S]) :- unzip(T, R, S).
zip(A, B, AB) :- unzip(AB, A, B).
make_list(0, X, []).
make_list(Len, X, [X|L]) :- Len > 0, Len1 is Len - 1, make_list(Len1, X, L).
append([], T, T).
append([X|R], S, [X|T]) :- append(R, S, T).
append(LoL, L) :- append2(LoL, [], L).
append2([], Acc, Acc).
append2([L|T], Acc, Out) :- append2(T, Acc1, Out), append(Acc, L, Acc1).
prefix(A, B) :- append(A, _, B).
select(X, [X|_], Y, [Y|_]).
select(X, [_|XList], Y, [_|YList]) :- select(X, XList, Y, YList).
selectchk(X, [X|_], Y, [Y|_]).
selectchk(X, [X1|XList], Y, [Y1|YList]) :- \+ (X1 = X, Y1 = Y), selectchk(X, XList, Y, YList).
nth0(0, [X|L], X, L).
nth0(I, [Y|L], X, [Y|R]) :- length(L, Len), between(1, Len, I), J is I - 1, nth0(J, L, X, R).
nth0(I, L, X) :- nth0(I, L, X, _).
nth1(I, L, X) :- nth1(I, L, X, _).
nth1(I, L, X, R) :- J is I - 1, nth0(J, L, X, R).
last(List, Last) :- append(_, [Last], List).
head([H|_], H).
reverse(L1, L2) :- reverse(L1, [], L2).
reverse([], L, L).
reverse([X|R], S, T) :- reverse(R, [X|S], T).
permutation([], []).
permutation([X|R], [Y|S]) :- select(Y, [X|R], T), permutation(T, S).
flatten(In, Out) :- flatten(In, [], Out).
flatten([], Acc, Acc).
flatten([H|T], Acc, List) :- flatten(H, Acc, Acc1), flatten(T, Acc1, List).
flatten(H, Acc, List) :- \+ is_list(H), append(Acc, [H], List).
is_set(List) :- sort(List, Set), same_length(List, Set).
proper_length(List, Length) :- is_list(List), length(List, Length).
same_length(List1, List2) :- length(List1, L), length(List2, L).
intersection([], _, []).
intersection([X|T], Set2, [X|R]) :- memberchk(X, Set2), intersection(T, Set2, R).
intersection([X|T], Set2, R) :- \+ memberchk(X, Set2), intersection(T, Set2, R).
union([], Set2, Set2).
union([X|T], Set2, R) :- memberchk(X, Set2), union(T, Set2, R).
union([X|T], Set2, [X|R]) :- \+ memberchk(X, Set2), union(T, Set2, R).
subset([], _).
subset([X|T], Set) :- memberchk(X, Set), subset(T, Set).
subtract([], _, []).
subtract([X|T], Delete, R) :- memberchk(X, Delete), subtract(T, Delete, R).
subtract([X|T], Delete, [X|R]) :- \+ memberchk(X, Delete), subtract(T, Delete, R).
delete([], _, []).
delete([H|T], Elem, [H|R]) :- Elem \= H, delete(T, Elem, R).
delete([H|T], Elem, R) :- \+ Elem \= H, delete(T, Elem, R).
nextto(X, Y, [X, Y|_]).
nextto(X, Y, [_|T]) :- nextto(X, Y, T).
"#;

/// ProbLog 2.3.0's `library(apply)`.
const APPLY: &str = r#"
include(P, [], []).
include(P, [X|T], [X|S]) :- call(P, X), include(P, T, S).
include(P, [X|T], S) :- \+ call(P, X), include(P, T, S).
exclude(P, [], []).
exclude(P, [X|T], [X|S]) :- \+ call(P, X), exclude(P, T, S).
exclude(P, [X|T], S) :- call(P, X), exclude(P, T, S).
partition(_, [], [], []).
partition(P, [X|R], [X|S], T) :- call(P, X), partition(P, R, S, T).
partition(P, [X|R], S, [X|T]) :- \+ call(P, X), partition(P, R, S, T).
partition(_, [], [], [], []).
partition(P, [X|R], [X|S], T, U) :- call(P, X, <), partition(P, R, S, T, U).
partition(P, [X|R], S, [X|T], U) :- call(P, X, =), partition(P, R, S, T, U).
partition(P, [X|R], S, T, [X|U]) :- call(P, X, >), partition(P, R, S, T, U).
maplist(_, []).
maplist(P, [A|S]) :- call(P, A), maplist(P, S).
maplist(_, [], []).
maplist(P, [A|S], [B|T]) :- call(P, A, B), maplist(P, S, T).
convlist(_, [], []).
convlist(P, [A|S], [B|T]) :- call(P, A, B), convlist(P, S, T).
convlist(P, [A|S], T) :- \+ call(P, A, _), convlist(P, S, T).
maplist(_, [], [], []).
maplist(P, [A|S], [B|T], [C|R]) :- call(P, A, B, C), maplist(P, S, T, R).
maplist(_, [], [], [], []).
maplist(P, [A|S], [B|T], [C|R], [D|U]) :- call(P, A, B, C, D), maplist(P, S, T, R, U).
foldl(_, [], RR, RR).
foldl(P, [L1|LR], L0, RR) :- call(P, L1, L0, R), foldl(P, LR, R, RR).
foldl(_, [], [], RR, RR).
foldl(P, [L1|LR1], [L2|LR2], L0, RR) :- call(P, L1, L2, L0, R), foldl(P, LR1, LR2, R, RR).
foldl(_, [], [], [], RR, RR).
foldl(P, [L1|LR1], [L2|LR2], [L3|LR3], L0, RR) :-
    call(P, L1, L2, L3, L0, R), foldl(P, LR1, LR2, LR3, R, RR).
foldl(_, [], [], [], [], RR, RR).
foldl(P, [L1|LR1], [L2|LR2], [L3|LR3], [L4|LR4], L0, RR) :-
    call(P, L1, L2, L3, L4, L0, R), foldl(P, LR1, LR2, LR3, LR4, R, RR).
foldl_noinit(P, [], []).
foldl_noinit(P, [L1|LR], RR) :- foldl(P, LR, L1, RR).
scanl(_, [], _, []).
scanl(P, [L1|LR], L0, [R|RR]) :- call(P, L1, L0, R), scanl(P, LR, R, RR).
scanl(_, [], [], _, []).
scanl(P, [L1|LR1], [L2|LR2], L0, [R|RR]) :- call(P, L1, L2, L0, R), scanl(P, LR1, LR2, R, RR).
scanl(_, [], [], [], _, []).
scanl(P, [L1|LR1], [L2|LR2], [L3|LR3], L0, [R|RR]) :-
    call(P, L1, L2, L3, L0, R), scanl(P, LR1, LR2, LR3, R, RR).
scanl(_, [], [], [], [], _, []).
scanl(P, [L1|LR1], [L2|LR2], [L3|LR3], [L4|LR4], L0, [R|RR]) :-
    call(P, L1, L2, L3, L4, L0, R), scanl(P, LR1, LR2, LR3, LR4, R, RR).
"#;

/// ProbLog 2.3.0's `library(aggregate)` (`all/3` and `enum_groups/4` are built-ins here).
const AGGREGATE: &str = r#"
aggregate(AggFunc, Var, Group, Body, (Group, Result)) :-
    all([Group, Body, Var], Body, L),
    maplist(nth0(0), L, LG),
    maplist(nth0(2), L, LV),
    enum_groups(LG, LV, Group, Values),
    call(AggFunc, Values, Result).
avg(L, Avg) :- sum(L, Sum), length(L, Count), Avg is Sum / Count.
sum(L, Sum) :- sum(L, 0, Sum).
min([H|T], Min) :- min(T, H, Min).
max([H|T], Max) :- max(T, H, Max).
sum([], Acc, Acc).
sum([X|T], Acc, Sum) :- Acc1 is Acc + X, sum(T, Acc1, Sum).
min([], Acc, Acc).
min([X|T], Acc, Min) :- X < Acc, min(T, X, Min).
min([X|T], Acc, Min) :- X >= Acc, min(T, Acc, Min).
max([], Acc, Acc).
max([X|T], Acc, Max) :- X >= Acc, max(T, X, Max).
max([X|T], Acc, Max) :- X < Acc, max(T, Acc, Max).
"#;

/// ProbLog 2.3.0's `library(scope)` (`try_call/1` is a built-in).
const SCOPE: &str = r#"
C:R :- nonvar(R), R = (A, B),  C:A, C:B.
C:R :- nonvar(C), C = [C1|_], C1:R.
C:R :- nonvar(C), \+ is_list(C), [C]:R.
List:Predicate :- nonvar(List), select(X, List, R), [X|R]:Predicate.
_:Pred :- nonvar(Pred), try_call(Pred).
"#;
