//! ProbLog 2 syntax: tokenizer and operator-precedence parser producing clause terms.
//!
//! Nesting (parentheses, arguments, prefix operators) is limited to [`MAX_NESTING`] levels and lists
//! to [`MAX_LIST`] elements, so that malformed or adversarial input fails with a message instead of
//! exhausting the stack. Chains of `,` and `;` are parsed iteratively.

use crate::term::{ops, Sym, Term};
use crate::Error;

/// Maximum nesting depth of parentheses, arguments and prefix operators.
pub const MAX_NESTING: usize = 400;
/// Maximum number of elements in one list literal.
pub const MAX_LIST: usize = 5_000;

/// A position in the source: 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Loc {
    /// Line (1-based).
    pub line: u32,
    /// Column (1-based, in characters).
    pub col: u32,
}

impl std::fmt::Display for Loc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.line, self.col)
    }
}

/// One parsed clause: the term (clause-local variables are `Var(0..nvars)`) and where it starts.
#[derive(Clone, Debug)]
pub struct ParsedClause {
    /// The clause as a term (`H :- B`, `:- D`, `P::H`, facts…).
    pub term: Term,
    /// Number of distinct variables (`Var(i)` for `i < nvars`).
    pub nvars: u32,
    /// Names of the variables, by index (`_` variables get `_`).
    pub var_names: Vec<String>,
    /// Where the clause starts.
    pub loc: Loc,
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Name(String),
    Quoted(String),
    Var(String),
    Int(i64),
    Float(f64),
    Str(String),
    Open,
    OpenCT,
    Close,
    LBrack,
    RBrack,
    LBrace,
    Comma,
    Bar,
    End,
}

struct Lexer<'a> {
    chars: Vec<char>,
    pos: usize,
    line: u32,
    col: u32,
    _src: &'a str,
}

fn is_symbol_char(c: char) -> bool {
    "+-*/\\^<>=~:.?@#&$".contains(c)
}

fn is_alnum(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

impl<'a> Lexer<'a> {
    fn new(src: &'a str) -> Self {
        Lexer {
            chars: src.chars().collect(),
            pos: 0,
            line: 1,
            col: 1,
            _src: src,
        }
    }

    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn peek_at(&self, k: usize) -> Option<char> {
        self.chars.get(self.pos + k).copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.chars.get(self.pos).copied()?;
        self.pos += 1;
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }

    fn loc(&self) -> Loc {
        Loc {
            line: self.line,
            col: self.col,
        }
    }

    /// Skips whitespace and comments; reports whether any was skipped.
    fn skip_layout(&mut self) -> Result<bool, (Loc, String)> {
        let start = self.pos;
        loop {
            match self.peek() {
                Some(c) if c.is_whitespace() => {
                    self.bump();
                }
                Some('%') => {
                    while let Some(c) = self.peek() {
                        if c == '\n' {
                            break;
                        }
                        self.bump();
                    }
                }
                Some('/') if self.peek_at(1) == Some('*') => {
                    let loc = self.loc();
                    self.bump();
                    self.bump();
                    loop {
                        match self.bump() {
                            None => return Err((loc, "unterminated block comment".into())),
                            Some('*') if self.peek() == Some('/') => {
                                self.bump();
                                break;
                            }
                            _ => {}
                        }
                    }
                }
                _ => break,
            }
        }
        Ok(self.pos > start)
    }

    /// Next token, its location, and whether layout preceded it.
    fn next(&mut self) -> PResult<Option<Spanned>> {
        let layout = self.skip_layout()?;
        let loc = self.loc();
        let c = match self.peek() {
            None => return Ok(None),
            Some(c) => c,
        };
        let tok = if c.is_ascii_digit() {
            self.number(loc)?
        } else if c == '_' || c.is_uppercase() {
            let mut s = String::new();
            while let Some(c) = self.peek().filter(|c| is_alnum(*c)) {
                s.push(c);
                self.bump();
            }
            Tok::Var(s)
        } else if c.is_alphabetic() {
            let mut s = String::new();
            while let Some(c) = self.peek().filter(|c| is_alnum(*c)) {
                s.push(c);
                self.bump();
            }
            Tok::Name(s)
        } else if c == '\'' || c == '"' {
            let quote = c;
            let mut s = String::new();
            s.push(quote);
            self.bump();
            loop {
                match self.bump() {
                    None => {
                        return Err((
                            loc,
                            format!(
                                "unterminated quoted {}",
                                if quote == '"' { "string" } else { "atom" }
                            ),
                        ))
                    }
                    Some('\\') => {
                        s.push('\\');
                        match self.bump() {
                            Some(e) => s.push(e),
                            None => return Err((loc, "unterminated quoted atom".into())),
                        }
                    }
                    Some(ch) if ch == quote => {
                        s.push(quote);
                        break;
                    }
                    Some(ch) => s.push(ch),
                }
            }
            if quote == '"' {
                Tok::Str(s)
            } else {
                Tok::Quoted(s)
            }
        } else if c == '(' {
            self.bump();
            if layout {
                Tok::Open
            } else {
                Tok::OpenCT
            }
        } else if c == ')' {
            self.bump();
            Tok::Close
        } else if c == '[' {
            self.bump();
            Tok::LBrack
        } else if c == ']' {
            self.bump();
            Tok::RBrack
        } else if c == '{' {
            self.bump();
            Tok::LBrace
        } else if c == ',' {
            self.bump();
            Tok::Comma
        } else if c == '|' {
            self.bump();
            Tok::Bar
        } else if c == '!' || c == ';' {
            self.bump();
            Tok::Name(c.to_string())
        } else if c == '.'
            && self
                .peek_at(1)
                .is_none_or(|n| n.is_whitespace() || n == '%')
        {
            self.bump();
            Tok::End
        } else if is_symbol_char(c) {
            let mut s = String::new();
            while let Some(c) = self.peek().filter(|c| is_symbol_char(*c)) {
                if c == '.'
                    && self
                        .peek_at(1)
                        .is_none_or(|n| n.is_whitespace() || n == '%')
                    && !s.is_empty()
                {
                    break;
                }
                s.push(c);
                self.bump();
            }
            Tok::Name(s)
        } else {
            return Err((loc, format!("unexpected character '{c}'")));
        };
        Ok(Some((tok, loc, layout)))
    }

    fn number(&mut self, loc: Loc) -> Result<Tok, (Loc, String)> {
        let mut s = String::new();
        if self.peek() == Some('0') && matches!(self.peek_at(1), Some('x') | Some('o') | Some('b'))
        {
            let radix = match self.peek_at(1) {
                Some('x') => 16,
                Some('o') => 8,
                _ => 2,
            };
            if self.peek_at(2).is_some_and(|c| c.is_digit(radix)) {
                self.bump();
                self.bump();
                while let Some(c) = self.peek().filter(|c| c.is_digit(radix)) {
                    s.push(c);
                    self.bump();
                }
                return i64::from_str_radix(&s, radix)
                    .map(Tok::Int)
                    .map_err(|_| (loc, "integer literal out of range".into()));
            }
        }
        if self.peek() == Some('0') && self.peek_at(1) == Some('\'') {
            return Err((loc, "unsupported: character code literals (0'c)".into()));
        }
        while let Some(c) = self.peek().filter(|c| c.is_ascii_digit()) {
            s.push(c);
            self.bump();
        }
        let mut float = false;
        if self.peek() == Some('.') && self.peek_at(1).is_some_and(|c| c.is_ascii_digit()) {
            float = true;
            s.push('.');
            self.bump();
            while let Some(c) = self.peek().filter(|c| c.is_ascii_digit()) {
                s.push(c);
                self.bump();
            }
        }
        if matches!(self.peek(), Some('e') | Some('E')) {
            let sign = matches!(self.peek_at(1), Some('+') | Some('-'));
            let digit_at = if sign { 2 } else { 1 };
            if self.peek_at(digit_at).is_some_and(|c| c.is_ascii_digit()) {
                float = true;
                s.push('e');
                self.bump();
                if sign {
                    s.push(self.bump().expect("sign"));
                }
                while let Some(c) = self.peek().filter(|c| c.is_ascii_digit()) {
                    s.push(c);
                    self.bump();
                }
            }
        }
        if float {
            s.parse::<f64>()
                .map(Tok::Float)
                .map_err(|_| (loc, format!("bad float literal {s}")))
        } else {
            s.parse::<i64>()
                .map(Tok::Int)
                .map_err(|_| (loc, "integer literal out of range (64 bits)".into()))
        }
    }
}

struct Parser {
    toks: Vec<(Tok, Loc, bool)>,
    pos: usize,
    vars: Vec<String>,
    nvars: u32,
    depth: usize,
    end_loc: Loc,
}

type PResult<T> = Result<T, (Loc, String)>;
/// A token, where it starts, and whether layout preceded it.
type Spanned = (Tok, Loc, bool);

fn name_of(tok: &Tok) -> Option<&str> {
    match tok {
        Tok::Name(s) => Some(s),
        Tok::Comma => Some(","),
        Tok::Bar => Some("|"),
        _ => None,
    }
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }

    fn loc(&self) -> Loc {
        self.toks.get(self.pos).map_or(self.end_loc, |t| t.1)
    }

    fn advance(&mut self) -> Option<(Tok, Loc, bool)> {
        let t = self.toks.get(self.pos).cloned();
        self.pos += 1;
        t
    }

    fn expect(&mut self, want: &Tok, what: &str) -> PResult<()> {
        match self.peek() {
            Some(t) if t == want => {
                self.pos += 1;
                Ok(())
            }
            _ => Err((self.loc(), format!("expected {what}"))),
        }
    }

    fn var(&mut self, name: &str) -> Term {
        if name == "_" {
            self.vars.push("_".into());
        } else if let Some(i) = self.vars.iter().position(|v| v == name) {
            return Term::Var(i as u32);
        } else {
            self.vars.push(name.into());
        }
        self.nvars += 1;
        Term::Var(self.nvars - 1)
    }

    /// Can the current token start a term?
    fn starts_term(&self) -> bool {
        match self.peek() {
            None | Some(Tok::End) | Some(Tok::Close) | Some(Tok::RBrack) | Some(Tok::Comma)
            | Some(Tok::Bar) => false,
            Some(Tok::Name(n)) => {
                ops::infix(n).is_none()
                    || ops::prefix(n).is_some()
                    || self
                        .toks
                        .get(self.pos + 1)
                        .is_some_and(|t| t.0 == Tok::OpenCT)
            }
            _ => true,
        }
    }

    fn parse(&mut self, max: u32) -> PResult<(Term, u32)> {
        // Nesting is bounded by MAX_NESTING; grow the stack on demand so that bound is safe on
        // small thread stacks (and in unoptimised builds) too.
        stacker::maybe_grow(64 * 1024, 2 * 1024 * 1024, || self.parse_nested(max))
    }

    fn parse_nested(&mut self, max: u32) -> PResult<(Term, u32)> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err((
                self.loc(),
                format!("term nested deeper than {MAX_NESTING} levels"),
            ));
        }
        let (mut left, mut left_prec) = self.primary(max)?;
        while let Some(name) = self.peek().and_then(name_of) {
            let name = name.to_string();
            let Some((p, kind)) = ops::infix(&name) else {
                break;
            };
            let left_max = if kind == "yfx" { p } else { p - 1 };
            if p > max || left_prec > left_max {
                break;
            }
            let right_max = if kind == "xfy" { p } else { p - 1 };
            self.advance();
            let sym = Sym::new(&name);
            if kind == "xfy" {
                // Right-associative chain, parsed iteratively and folded from the right.
                let mut items = vec![left];
                loop {
                    let (r, _) = self.parse(right_max - 1)?;
                    items.push(r);
                    let again = self.peek().and_then(name_of).is_some_and(|n| n == name);
                    if !again {
                        break;
                    }
                    self.advance();
                }
                let mut acc = items.pop().expect("chain item");
                while let Some(l) = items.pop() {
                    acc = Term::op(sym, vec![l, acc]);
                }
                left = acc;
            } else {
                let (right, _) = self.parse(right_max)?;
                left = Term::op(sym, vec![left, right]);
            }
            left_prec = p;
        }
        self.depth -= 1;
        Ok((left, left_prec))
    }

    fn arglist(&mut self) -> PResult<Vec<Term>> {
        let mut args = Vec::new();
        loop {
            let (a, _) = self.parse(999)?;
            args.push(a);
            match self.peek() {
                Some(Tok::Comma) => {
                    self.advance();
                }
                Some(Tok::Close) => {
                    self.advance();
                    return Ok(args);
                }
                _ => return Err((self.loc(), "expected ',' or ')' in argument list".into())),
            }
        }
    }

    fn primary(&mut self, max: u32) -> PResult<(Term, u32)> {
        let loc = self.loc();
        let Some((tok, _, _)) = self.advance() else {
            return Err((loc, "unexpected end of clause".into()));
        };
        match tok {
            Tok::Int(i) => Ok((Term::Int(i), 0)),
            Tok::Float(x) => Ok((Term::float(x), 0)),
            Tok::Var(v) => Ok((self.var(&v), 0)),
            Tok::Str(s) => Ok((Term::Str(Sym::new(&s)), 0)),
            Tok::Open | Tok::OpenCT => {
                let (t, _) = self.parse(1200)?;
                self.expect(&Tok::Close, "')'")?;
                Ok((t, 0))
            }
            Tok::LBrack => {
                if self.peek() == Some(&Tok::RBrack) {
                    self.advance();
                    return self.after_name("[]".into(), false, max, loc);
                }
                let mut items = Vec::new();
                loop {
                    let (a, _) = self.parse(999)?;
                    items.push(a);
                    if items.len() > MAX_LIST {
                        return Err((loc, format!("list literal longer than {MAX_LIST} elements")));
                    }
                    match self.peek() {
                        Some(Tok::Comma) => {
                            self.advance();
                        }
                        Some(Tok::Bar) => {
                            self.advance();
                            let (tail, _) = self.parse(999)?;
                            self.expect(&Tok::RBrack, "']'")?;
                            return Ok((Term::list(items, tail), 0));
                        }
                        Some(Tok::RBrack) => {
                            self.advance();
                            return Ok((Term::list(items, Term::atom("[]")), 0));
                        }
                        _ => return Err((self.loc(), "expected ',', '|' or ']' in list".into())),
                    }
                }
            }
            Tok::LBrace => Err((loc, "unsupported: curly-brace terms".into())),
            Tok::Name(n) => self.after_name(n, false, max, loc),
            Tok::Quoted(q) => self.after_name(q, true, max, loc),
            Tok::Comma => Err((loc, "unexpected ','".into())),
            Tok::Bar => Err((loc, "unexpected '|'".into())),
            Tok::Close => Err((loc, "unexpected ')'".into())),
            Tok::RBrack => Err((loc, "unexpected ']'".into())),
            Tok::End => Err((loc, "unexpected end of clause".into())),
        }
    }

    fn after_name(
        &mut self,
        name: String,
        quoted: bool,
        max: u32,
        loc: Loc,
    ) -> PResult<(Term, u32)> {
        if self.peek() == Some(&Tok::OpenCT) {
            self.advance();
            let args = self.arglist()?;
            return Ok((Term::app(Sym::new(&name), args), 0));
        }
        if !quoted {
            if name == "-" || name == "+" {
                if let Some(Tok::Int(_) | Tok::Float(_)) = self.peek() {
                    let neg = name == "-";
                    let (t, _, _) = self.advance().expect("number token");
                    return Ok((
                        match t {
                            Tok::Int(i) => Term::Int(if neg { -i } else { i }),
                            Tok::Float(x) => Term::float(if neg { -x } else { x }),
                            _ => unreachable!("number token"),
                        },
                        0,
                    ));
                }
            }
            if let Some((p, kind)) = ops::prefix(&name) {
                if self.starts_term() {
                    let p = p.min(max);
                    let arg_max = if kind == "fy" { p } else { p - 1 };
                    let (arg, _) = self.parse(arg_max)?;
                    return Ok((Term::op(Sym::new(&name), vec![arg]), p));
                }
            }
        }
        let _ = loc;
        Ok((Term::Atom(Sym::new(&name)), 0))
    }
}

/// Parses a whole program into clauses. Errors carry the position: `line:col: message`.
pub fn parse_program(src: &str) -> Result<Vec<ParsedClause>, Error> {
    let mut lexer = Lexer::new(src);
    let mut clauses = Vec::new();
    let mut toks: Vec<(Tok, Loc, bool)> = Vec::new();
    loop {
        let next = lexer
            .next()
            .map_err(|(loc, msg)| Error::Syntax { loc, msg })?;
        match next {
            None => {
                if let Some(first) = toks.first() {
                    return Err(Error::Syntax {
                        loc: first.1,
                        msg: "clause not terminated by '.'".into(),
                    });
                }
                return Ok(clauses);
            }
            Some((Tok::End, end_loc, _)) => {
                if toks.is_empty() {
                    return Err(Error::Syntax {
                        loc: end_loc,
                        msg: "empty clause".into(),
                    });
                }
                let loc = toks[0].1;
                let mut p = Parser {
                    toks: std::mem::take(&mut toks),
                    pos: 0,
                    vars: Vec::new(),
                    nvars: 0,
                    depth: 0,
                    end_loc,
                };
                let (term, _) = p
                    .parse(1200)
                    .map_err(|(loc, msg)| Error::Syntax { loc, msg })?;
                if p.pos < p.toks.len() {
                    return Err(Error::Syntax {
                        loc: p.loc(),
                        msg: "operator expected".into(),
                    });
                }
                clauses.push(ParsedClause {
                    term,
                    nvars: p.nvars,
                    var_names: p.vars,
                    loc,
                });
            }
            Some(t) => toks.push(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::Show;

    fn show(src: &str) -> String {
        let cs = parse_program(src).unwrap();
        Show(&cs[0].term).to_string()
    }

    #[test]
    fn operators_and_lists() {
        assert_eq!(show("q(1 + 2 * 3)."), "q(1+2*3)");
        assert_eq!(show("q((1+2)*3)."), "q((1+2)*3)");
        assert_eq!(show("q(1-2-3)."), "q(1-2-3)");
        assert_eq!(show("q(1-(2-3))."), "q(1-(2-3))");
        assert_eq!(show("q(2^3^4)."), "q(2^3^4)");
        assert_eq!(show("q([a,b|c])."), "q([a, b | c])");
        assert_eq!(show("q(- 2, -(2), - a, a- -1)."), "q(-2,-(2),-a,a--1)");
        assert_eq!(show("q(x mod y)."), "q(x mod y)");
        assert_eq!(show("q((a,b))."), "q((a, b))");
        assert_eq!(show("q('Foo bar', \"s\")."), "q('Foo bar',\"s\")");
        assert_eq!(show("q(1.0e10, 1e3)."), "q(10000000000.0,1000.0)");
        assert_eq!(show("a :- b, c ; d."), "a:-(b, c); d");
    }

    #[test]
    fn syntax_errors_have_positions() {
        let e = parse_program("a.\nb :- c(.\n").unwrap_err();
        assert!(e.to_string().starts_with("2:8:"), "{e}");
        let e = parse_program("a :- b").unwrap_err();
        assert!(e.to_string().contains("not terminated"), "{e}");
    }

    #[test]
    fn deep_nesting_fails_cleanly() {
        let src = format!("a({}x{}).", "f(".repeat(100_000), ")".repeat(100_000));
        let e = parse_program(&src).unwrap_err();
        assert!(e.to_string().contains("nested deeper"), "{e}");
        let src = format!("a :- {}.", vec!["b"; 100_000].join(", "));
        assert!(parse_program(&src).is_ok());
    }
}
