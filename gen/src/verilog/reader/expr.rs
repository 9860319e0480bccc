//! Expressions and statements of the emitted Verilog: the grammar of what
//! rust-hdl writes inside a block's `always` and `initial` processes
//! (identifiers, sized and unsized literals, indexing, unary, binary and
//! ternary operators at Verilog's precedence, parentheses, concatenation),
//! and the two statement shapes that carry operands (`if (e) begin` and an
//! assignment). What it does not cover it refuses (None); the width
//! rewriter counts those statements.

#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Expr {
    Id(String),
    /// A literal: width (None: unsized), value, and its text.
    Lit(Option<u32>, u128, String),
    Index(Box<Expr>, Box<Expr>),
    Unary(String, Box<Expr>),
    Binary(String, Box<Expr>, Box<Expr>),
    Ternary(Box<Expr>, Box<Expr>, Box<Expr>),
    Paren(Box<Expr>),
    Concat(Vec<Expr>),
}

fn tokenize(s: &str) -> Option<Vec<String>> {
    let c: Vec<char> = s.chars().collect();
    let mut out = vec![];
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch.is_whitespace() {
            i += 1;
        } else if ch.is_ascii_alphabetic() || ch == '_' {
            let st = i;
            while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '_' || c[i] == '$') {
                i += 1;
            }
            out.push(c[st..i].iter().collect());
        } else if ch.is_ascii_digit() {
            let st = i;
            while i < c.len() && c[i].is_ascii_digit() {
                i += 1;
            }
            if i < c.len() && c[i] == '\'' {
                i += 1;
                if i >= c.len() || !matches!(c[i], 'b' | 'h' | 'd') {
                    return None;
                }
                i += 1;
                while i < c.len() && (c[i].is_ascii_hexdigit() || c[i] == '_') {
                    i += 1;
                }
            }
            out.push(c[st..i].iter().collect());
        } else {
            let three: String = c[i..(i + 3).min(c.len())].iter().collect();
            let two: String = c[i..(i + 2).min(c.len())].iter().collect();
            if three == ">>>" || three == "<<<" {
                out.push(three);
                i += 3;
            } else if ["<<", ">>", "<=", ">=", "==", "!=", "&&", "||"].contains(&two.as_str()) {
                out.push(two);
                i += 2;
            } else if "+-*&|^~!<>()[]{}?:,".contains(ch) {
                out.push(ch.to_string());
                i += 1;
            } else {
                return None;
            }
        }
    }
    Some(out)
}

pub(crate) fn parse_literal(t: &str) -> Option<Expr> {
    if let Some((w, rest)) = t.split_once('\'') {
        let width: u32 = w.parse().ok()?;
        let (base, digits) = rest.split_at(1);
        let digits = digits.replace('_', "");
        let radix = match base {
            "b" => 2,
            "h" => 16,
            _ => 10,
        };
        let value = u128::from_str_radix(&digits, radix).ok()?;
        Some(Expr::Lit(Some(width), value, t.to_string()))
    } else {
        let value: u128 = t.parse().ok()?;
        Some(Expr::Lit(None, value, t.to_string()))
    }
}

struct Parser {
    toks: Vec<String>,
    pos: usize,
}

/// Binary operators by binding strength (weakest first).
const LEVELS: &[&[&str]] = &[
    &["||"],
    &["&&"],
    &["|"],
    &["^"],
    &["&"],
    &["==", "!="],
    &["<", "<=", ">", ">="],
    &["<<", ">>", ">>>", "<<<"],
    &["+", "-"],
    &["*"],
];

impl Parser {
    fn peek(&self) -> Option<&str> {
        self.toks.get(self.pos).map(String::as_str)
    }
    fn eat(&mut self, t: &str) -> bool {
        if self.peek() == Some(t) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn expr(&mut self) -> Option<Expr> {
        let cond = self.binary(0)?;
        if self.eat("?") {
            let a = self.expr()?;
            if !self.eat(":") {
                return None;
            }
            let b = self.expr()?;
            return Some(Expr::Ternary(Box::new(cond), Box::new(a), Box::new(b)));
        }
        Some(cond)
    }
    fn binary(&mut self, level: usize) -> Option<Expr> {
        if level == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.binary(level + 1)?;
        while let Some(op) = self
            .peek()
            .filter(|t| LEVELS[level].contains(t))
            .map(str::to_string)
        {
            self.pos += 1;
            let rhs = self.binary(level + 1)?;
            lhs = Expr::Binary(op, Box::new(lhs), Box::new(rhs));
        }
        Some(lhs)
    }
    fn unary(&mut self) -> Option<Expr> {
        for op in ["~", "!", "&", "|", "^", "-"] {
            if self.eat(op) {
                return Some(Expr::Unary(op.to_string(), Box::new(self.unary()?)));
            }
        }
        self.postfix()
    }
    fn postfix(&mut self) -> Option<Expr> {
        let mut e = self.primary()?;
        while self.eat("[") {
            let i = self.expr()?;
            if !self.eat("]") {
                return None;
            }
            e = Expr::Index(Box::new(e), Box::new(i));
        }
        Some(e)
    }
    fn primary(&mut self) -> Option<Expr> {
        let t = self.peek()?.to_string();
        self.pos += 1;
        if t == "(" {
            let e = self.expr()?;
            return self.eat(")").then(|| Expr::Paren(Box::new(e)));
        }
        if t == "{" {
            let mut parts = vec![self.expr()?];
            while self.eat(",") {
                parts.push(self.expr()?);
            }
            return self.eat("}").then_some(Expr::Concat(parts));
        }
        if t.starts_with(|c: char| c.is_ascii_digit()) {
            return parse_literal(&t);
        }
        if t.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
            return Some(Expr::Id(t));
        }
        None
    }
}

/// One expression, all of `s`, or None when the grammar does not cover it.
pub(crate) fn parse(s: &str) -> Option<Expr> {
    let mut p = Parser {
        toks: tokenize(s)?,
        pos: 0,
    };
    let e = p.expr()?;
    (p.pos == p.toks.len()).then_some(e)
}

/// The expression as Verilog, spaced as rust-hdl spaces it.
pub(crate) fn print(e: &Expr) -> String {
    match e {
        Expr::Id(n) => n.clone(),
        Expr::Lit(_, _, t) => t.clone(),
        Expr::Index(a, i) => format!("{}[{}]", print(a), print(i)),
        Expr::Unary(op, a) => format!("{op}{}", print(a)),
        Expr::Binary(op, a, b) => format!("{} {op} {}", print(a), print(b)),
        Expr::Ternary(c, a, b) => format!("{} ? {} : {}", print(c), print(a), print(b)),
        Expr::Paren(a) => format!("({})", print(a)),
        Expr::Concat(v) => format!("{{{}}}", v.iter().map(print).collect::<Vec<_>>().join(", ")),
    }
}

/// A statement with operands, as rust-hdl writes one per line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Statement {
    /// `if (cond) begin`, `end else if (cond) begin`, `else if (cond) begin`:
    /// the text before the condition.
    If { head: &'static str, cond: Expr },
    /// `[label: ][initial ]target op value;` with op `=` or `<=`.
    Assign {
        prefix: String,
        target: Expr,
        op: &'static str,
        value: Expr,
    },
}

/// The statement on `t` (a trimmed line), or None when it is not one of
/// the two shapes or an expression in it is outside the grammar.
pub(crate) fn statement(t: &str) -> Option<Statement> {
    for head in ["if (", "end else if (", "else if ("] {
        if let Some(rest) = t.strip_prefix(head) {
            let cond = parse(rest.strip_suffix(") begin")?)?;
            return Some(Statement::If { head, cond });
        }
    }
    let body = t.strip_suffix(';')?;
    let (prefix, body) = match body.split_once(": ") {
        Some((label, rest)) if !label.contains('=') => (format!("{label}: "), rest),
        _ => (String::new(), body),
    };
    let (prefix, body) = match body.strip_prefix("initial ") {
        Some(rest) => (format!("{prefix}initial "), rest),
        None => (prefix, body),
    };
    // The first of ` = ` and ` <= ` assigns; a later ` <= ` is a comparison.
    let blocking = body.find(" = ");
    let nonblocking = body.find(" <= ");
    let (lhs, op, rhs) = match (blocking, nonblocking) {
        (Some(b), Some(n)) if b < n => (&body[..b], "=", &body[b + 3..]),
        (_, Some(n)) => (&body[..n], "<=", &body[n + 4..]),
        (Some(b), None) => (&body[..b], "=", &body[b + 3..]),
        (None, None) => return None,
    };
    Some(Statement::Assign {
        prefix,
        target: parse(lhs)?,
        op,
        value: parse(rhs)?,
    })
}

/// The statement as a line (without its indentation).
pub(crate) fn print_statement(s: &Statement) -> String {
    match s {
        Statement::If { head, cond } => format!("{head}{}) begin", print(cond)),
        Statement::Assign {
            prefix,
            target,
            op,
            value,
        } => format!("{prefix}{} {op} {};", print(target), print(value)),
    }
}
