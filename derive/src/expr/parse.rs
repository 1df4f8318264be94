//! Parser for the model expression language: text such as `m*r^2` or `sin(theta1 - pi/2)` into an
//! [`Ast`].
//!
//! Grammar, loosest first:
//!
//! ```text
//! sum     := product (("+" | "-") product)*        left-associative
//! product := unary (("*" | "/") unary)*            left-associative
//! unary   := "-" unary | power                     so `-x^2` is `-(x^2)`
//! power   := primary ("^" unary)?                  right-associative: `a^b^c` is `a^(b^c)`
//! primary := NUMBER | NAME | NAME "(" args ")" | "(" sum ")"
//! args    := (sum ("," sum)*)?
//! NUMBER  := DIGITS ("." DIGITS)? (("e" | "E") ("+" | "-")? DIGITS)?
//! NAME    := IDENT ("." IDENT)?                     e.g. `frame2.theta`
//! IDENT   := [A-Za-z_][A-Za-z0-9_]*
//! ```
//!
//! Whitespace (spaces, tabs, newlines) between tokens is ignored. Every span is a byte range into
//! the source string.
//!
//! Bounded: the parser recurses only where the text nests (parentheses, calls, unary minus, the
//! exponent of `^`), and both that nesting and the depth of the tree it builds (where each
//! operator of a chain `a + b + c` adds a level) are checked against [`Limits::depth`] as they
//! grow, so no input can drive it, or the recursive passes over its tree, past the stack.
//! Number literals are bounded in digits and exponent before anything computes their value.

use crate::expr::ast::{Ast, AstKind, BinOp, Span};
use crate::model::Limits;

/// Why an expression could not be parsed, where, and what to write instead.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ParseError {
    /// What is wrong, e.g. "unexpected character `#`".
    pub message: String,
    /// Byte range inside the expression's source where the problem is.
    pub span: Span,
    /// What to write instead, when there is something useful to say.
    pub help: Option<String>,
}

/// Parses one expression under the default [`Limits`]. The whole of `src` must be a single
/// expression.
pub fn parse(src: &str) -> Result<Ast, ParseError> {
    parse_with(src, &Limits::default())
}

/// Parses one expression under `limits` (depth, number digits and exponents).
pub fn parse_with(src: &str, limits: &Limits) -> Result<Ast, ParseError> {
    let tokens = lex(src, limits)?;
    if tokens.is_empty() {
        return Err(ParseError {
            message: "empty expression".into(),
            span: Span {
                start: 0,
                end: src.len(),
            },
            help: Some("write an expression, e.g. `0`, `l` or `m*r^2`".into()),
        });
    }
    let mut parser = Parser {
        src,
        tokens,
        pos: 0,
        limits,
        nesting: 0,
    };
    let (ast, _) = parser.sum()?;
    if let Some(tok) = parser.peek() {
        return Err(trailing(src, tok));
    }
    Ok(ast)
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Number(String),
    Name(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
}

#[derive(Clone, Debug)]
struct Token {
    tok: Tok,
    span: Span,
}

fn span(start: usize, end: usize) -> Span {
    Span { start, end }
}

fn is_ident_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_'
}

fn is_ident_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

fn lex(src: &str, limits: &Limits) -> Result<Vec<Token>, ParseError> {
    let bytes = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        let single = match c {
            b' ' | b'\t' | b'\n' | b'\r' => {
                i += 1;
                continue;
            }
            b'+' => Some(Tok::Plus),
            b'-' => Some(Tok::Minus),
            b'*' => Some(Tok::Star),
            b'/' => Some(Tok::Slash),
            b'^' => Some(Tok::Caret),
            b'(' => Some(Tok::LParen),
            b')' => Some(Tok::RParen),
            b',' => Some(Tok::Comma),
            _ => None,
        };
        if let Some(tok) = single {
            i += 1;
            out.push(Token {
                tok,
                span: span(start, i),
            });
            continue;
        }
        if c.is_ascii_digit() {
            i = lex_number(src, start, limits)?;
            out.push(Token {
                tok: Tok::Number(src[start..i].to_string()),
                span: span(start, i),
            });
        } else if is_ident_start(c) {
            i = lex_name(src, start)?;
            out.push(Token {
                tok: Tok::Name(src[start..i].to_string()),
                span: span(start, i),
            });
        } else {
            return Err(unexpected_char(src, start));
        }
    }
    Ok(out)
}

/// Scans digits starting at `i`; returns the index after the last one.
fn digits(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        i += 1;
    }
    i
}

fn lex_number(src: &str, start: usize, limits: &Limits) -> Result<usize, ParseError> {
    let bytes = src.as_bytes();
    let mut i = digits(bytes, start);
    let mut count = i - start;
    if i < bytes.len() && bytes[i] == b'.' {
        let frac = digits(bytes, i + 1);
        if frac == i + 1 {
            return Err(ParseError {
                message: format!(
                    "number `{}` has no digits after its decimal point",
                    &src[start..=i]
                ),
                span: span(start, i + 1),
                help: Some(format!(
                    "write a digit after the point, e.g. `{}0`",
                    &src[start..=i]
                )),
            });
        }
        count += frac - i - 1;
        i = frac;
    }
    if count > limits.number_digits {
        return Err(ParseError {
            message: format!(
                "number `{}` has {count} digits, more than the limit of {} (number_digits)",
                &src[start..i],
                limits.number_digits
            ),
            span: span(start, i),
            help: Some(
                "write it with fewer digits and an exponent, e.g. `1.25e-3`; an f64 keeps 17 \
                 significant digits (this limit is fixed)"
                    .into(),
            ),
        });
    }
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        let end = digits(bytes, j);
        if end == j {
            return Err(ParseError {
                message: format!("number `{}` has an exponent without digits", &src[start..j]),
                span: span(start, j),
                help: Some("write the exponent's digits, e.g. `1e-3` or `2.5E4`".into()),
            });
        }
        let significant = src[j..end].trim_start_matches('0');
        let too_large = significant.len() > 9
            || significant.parse::<u32>().unwrap_or(0) > limits.number_exponent;
        if too_large {
            return Err(ParseError {
                message: format!(
                    "number `{}` has an exponent beyond the limit of {} (number_exponent, the range \
                     of an f64)",
                    &src[start..end],
                    limits.number_exponent
                ),
                span: span(start, end),
                help: Some(format!(
                    "write the value with an exponent between -{0} and {0}, or change the unit \
                     (this limit is fixed)",
                    limits.number_exponent
                )),
            });
        }
        i = end;
    }
    if i < bytes.len() && is_ident_char(bytes[i]) {
        let end = ident_end(bytes, i);
        return Err(ParseError {
            message: format!("number `{}` runs into `{}`", &src[start..i], &src[i..end]),
            span: span(start, end),
            help: Some(format!(
                "write `*` to multiply, e.g. `{}*{}`; a name cannot start with a digit",
                &src[start..i],
                &src[i..end]
            )),
        });
    }
    Ok(i)
}

fn ident_end(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() && is_ident_char(bytes[i]) {
        i += 1;
    }
    i
}

fn lex_name(src: &str, start: usize) -> Result<usize, ParseError> {
    let bytes = src.as_bytes();
    let mut i = ident_end(bytes, start);
    if i < bytes.len() && bytes[i] == b'.' {
        if i + 1 >= bytes.len() || !is_ident_start(bytes[i + 1]) {
            return Err(ParseError {
                message: format!("expected a name after `{}.`", &src[start..i]),
                span: span(start, i + 1),
                help: Some(format!(
                    "write a dotted name as BODY.COORDINATE, e.g. `{}.theta`",
                    &src[start..i]
                )),
            });
        }
        i = ident_end(bytes, i + 1);
        if i < bytes.len() && bytes[i] == b'.' {
            return Err(ParseError {
                message: format!("name `{}.` has more than one dot", &src[start..i]),
                span: span(start, i + 1),
                help: Some("a name may contain at most one dot, as in `frame2.theta`".into()),
            });
        }
    }
    Ok(i)
}

fn unexpected_char(src: &str, at: usize) -> ParseError {
    let c = src[at..].chars().next().unwrap_or('?');
    let help = match c {
        '.' => "write a digit before the decimal point, e.g. `0.5` rather than `.5`".to_string(),
        '[' | '{' => "group with round parentheses `(` and `)`".to_string(),
        ']' | '}' => "group with round parentheses `(` and `)`".to_string(),
        '×' | '·' => "write `*` for multiplication".to_string(),
        '−' => "write an ASCII minus `-`".to_string(),
        _ => "expressions contain numbers, names, `+ - * / ^`, parentheses and calls like `sin(x)`"
            .to_string(),
    };
    ParseError {
        message: format!("unexpected character `{c}`"),
        span: span(at, at + c.len_utf8()),
        help: Some(help),
    }
}

/// How a token is shown in messages.
fn show(src: &str, tok: &Token) -> String {
    format!("`{}`", &src[tok.span.start..tok.span.end])
}

fn trailing(src: &str, tok: &Token) -> ParseError {
    let help = match tok.tok {
        Tok::RParen => "remove this `)`: it has no matching `(`".to_string(),
        Tok::Number(_) | Tok::Name(_) | Tok::LParen => {
            "write an operator before it, e.g. `*` to multiply".to_string()
        }
        Tok::Comma => "a `,` only separates the arguments of a call like `f(a, b)`".to_string(),
        _ => "remove it, or write an operator between the two parts".to_string(),
    };
    ParseError {
        message: format!(
            "unexpected {} after the end of the expression",
            show(src, tok)
        ),
        span: tok.span,
        help: Some(help),
    }
}

struct Parser<'a> {
    src: &'a str,
    tokens: Vec<Token>,
    pos: usize,
    limits: &'a Limits,
    /// How deep the parser has recursed into nested text (parentheses, calls, unary minus,
    /// exponents); bounded by `limits.depth`.
    nesting: usize,
}

/// A parsed subtree and the depth of its tree (a leaf is 1).
type Node = (Ast, usize);

impl Parser<'_> {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos)
    }

    fn peek_tok(&self) -> Option<&Tok> {
        self.peek().map(|t| &t.tok)
    }

    fn next(&mut self) -> Option<Token> {
        let t = self.tokens.get(self.pos).cloned();
        if t.is_some() {
            self.pos += 1;
        }
        t
    }

    /// The error for an expression deeper than the depth limit, at `at`.
    fn too_deep(&self, at: Span) -> ParseError {
        ParseError {
            message: format!(
                "expression nests deeper than the limit of {} levels (depth; each parenthesis, \
                 unary minus, call, power and each operator of a chain counts one)",
                self.limits.depth
            ),
            span: at,
            help: Some(self.limits.raise_help(
                "depth",
                "split it into derived parameters or descriptors, remove redundant parentheses, ",
            )),
        }
    }

    /// Checks that a node of tree depth `depth` starting at `at` is within the limit.
    fn within(&self, depth: usize, at: Span) -> Result<usize, ParseError> {
        if depth > self.limits.depth {
            return Err(self.too_deep(at));
        }
        Ok(depth)
    }

    /// Runs `f` one level deeper into nested text that starts at `at`.
    fn nested<T>(
        &mut self,
        at: Span,
        f: impl FnOnce(&mut Self) -> Result<T, ParseError>,
    ) -> Result<T, ParseError> {
        if self.nesting >= self.limits.depth {
            return Err(self.too_deep(at));
        }
        self.nesting += 1;
        let out = f(self);
        self.nesting -= 1;
        out
    }

    fn binary(
        &self,
        op: BinOp,
        (a, da): Node,
        (b, db): Node,
        at: Span,
    ) -> Result<Node, ParseError> {
        let depth = self.within(1 + da.max(db), at)?;
        let span = span(a.span.start, b.span.end);
        Ok((
            Ast {
                kind: AstKind::Binary(op, Box::new(a), Box::new(b)),
                span,
            },
            depth,
        ))
    }

    fn sum(&mut self) -> Result<Node, ParseError> {
        let mut left = self.product()?;
        loop {
            let op = match self.peek_tok() {
                Some(Tok::Plus) => BinOp::Add,
                Some(Tok::Minus) => BinOp::Sub,
                _ => return Ok(left),
            };
            let at = self.next().expect("peeked").span;
            let right = self.product()?;
            left = self.binary(op, left, right, at)?;
        }
    }

    fn product(&mut self) -> Result<Node, ParseError> {
        let mut left = self.unary()?;
        loop {
            let op = match self.peek_tok() {
                Some(Tok::Star) => BinOp::Mul,
                Some(Tok::Slash) => BinOp::Div,
                _ => return Ok(left),
            };
            let at = self.next().expect("peeked").span;
            let right = self.unary()?;
            left = self.binary(op, left, right, at)?;
        }
    }

    fn unary(&mut self) -> Result<Node, ParseError> {
        if let Some(Tok::Minus) = self.peek_tok() {
            let minus = self.next().expect("peeked");
            let (operand, d) = self.nested(minus.span, Self::unary)?;
            let depth = self.within(1 + d, minus.span)?;
            let span = span(minus.span.start, operand.span.end);
            return Ok((
                Ast {
                    kind: AstKind::Neg(Box::new(operand)),
                    span,
                },
                depth,
            ));
        }
        self.power()
    }

    fn power(&mut self) -> Result<Node, ParseError> {
        let base = self.primary()?;
        if let Some(Tok::Caret) = self.peek_tok() {
            let at = self.next().expect("peeked").span;
            let exponent = self.nested(at, Self::unary)?;
            return self.binary(BinOp::Pow, base, exponent, at);
        }
        Ok(base)
    }

    /// The error for a missing operand: at the end of input, or at the token found instead.
    fn expected_operand(&self) -> ParseError {
        match self.peek() {
            None => {
                let end = self.src.len();
                let after = self
                    .pos
                    .checked_sub(1)
                    .and_then(|p| self.tokens.get(p))
                    .map(|t| show(self.src, t))
                    .unwrap_or_default();
                ParseError {
                    message: format!("unexpected end of expression after {after}"),
                    span: span(end, end),
                    help: Some(format!(
                        "finish the expression: write a number, name or `(` after {after}"
                    )),
                }
            }
            Some(tok) => {
                let help = match tok.tok {
                    Tok::Plus => "remove the `+`: there is no unary plus".to_string(),
                    Tok::RParen => {
                        "write an expression before the `)`; a call without arguments is not allowed"
                            .to_string()
                    }
                    Tok::Comma => "write an argument before the `,`".to_string(),
                    _ => "write a number, name or parenthesised expression here".to_string(),
                };
                ParseError {
                    message: format!(
                        "expected a number, name or `(`, found {}",
                        show(self.src, tok)
                    ),
                    span: tok.span,
                    help: Some(help),
                }
            }
        }
    }

    fn unclosed(&self, open: Span) -> ParseError {
        ParseError {
            message: "unclosed parenthesis".into(),
            span: open,
            help: Some("add a `)` to close this `(`".into()),
        }
    }

    fn primary(&mut self) -> Result<Node, ParseError> {
        let Some(tok) = self.peek().cloned() else {
            return Err(self.expected_operand());
        };
        match tok.tok {
            Tok::Number(n) => {
                self.pos += 1;
                Ok((
                    Ast {
                        kind: AstKind::Number(n),
                        span: tok.span,
                    },
                    1,
                ))
            }
            Tok::Name(name) => {
                self.pos += 1;
                if let Some(Tok::LParen) = self.peek_tok() {
                    let open = self.next().expect("peeked").span;
                    let (args, d) = self.nested(open, |p| p.args(open))?;
                    let depth = self.within(1 + d, tok.span)?;
                    let close = self.next().expect("args stops at `)`").span;
                    return Ok((
                        Ast {
                            kind: AstKind::Call {
                                name,
                                name_span: tok.span,
                                args,
                            },
                            span: span(tok.span.start, close.end),
                        },
                        depth,
                    ));
                }
                Ok((
                    Ast {
                        kind: AstKind::Symbol(name),
                        span: tok.span,
                    },
                    1,
                ))
            }
            Tok::LParen => {
                self.pos += 1;
                let (inner, depth) = self.nested(tok.span, Self::sum)?;
                match self.peek_tok() {
                    Some(Tok::RParen) => {
                        let close = self.next().expect("peeked").span;
                        Ok((
                            Ast {
                                kind: inner.kind,
                                span: span(tok.span.start, close.end),
                            },
                            depth,
                        ))
                    }
                    None => Err(self.unclosed(tok.span)),
                    Some(_) => {
                        let found = self.peek().expect("peeked");
                        Err(ParseError {
                            message: format!(
                                "expected `)` to close the `(` at offset {}, found {}",
                                tok.span.start,
                                show(self.src, found)
                            ),
                            span: found.span,
                            help: Some(
                                "write an operator here, or a `)` to close the parenthesis".into(),
                            ),
                        })
                    }
                }
            }
            _ => Err(self.expected_operand()),
        }
    }

    /// Parses call arguments after `(`; stops before the closing `)`. Returns them with the
    /// depth of the deepest.
    fn args(&mut self, open: Span) -> Result<(Vec<Ast>, usize), ParseError> {
        let mut args = Vec::new();
        let mut depth = 0;
        if let Some(Tok::RParen) = self.peek_tok() {
            return Ok((args, depth));
        }
        loop {
            let (arg, d) = self.sum()?;
            args.push(arg);
            depth = depth.max(d);
            match self.peek_tok() {
                Some(Tok::Comma) => self.pos += 1,
                Some(Tok::RParen) => return Ok((args, depth)),
                None => return Err(self.unclosed(open)),
                Some(_) => {
                    let found = self.peek().expect("peeked");
                    return Err(ParseError {
                        message: format!(
                            "expected `,` or `)` in the call's arguments, found {}",
                            show(self.src, found)
                        ),
                        span: found.span,
                        help: Some(
                            "separate arguments with `,` and close the call with `)`".into(),
                        ),
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Compact prefix form: `(+ a (* b c))`, `(neg x)`, `(sin x)`.
    fn show(a: &Ast) -> String {
        match &a.kind {
            AstKind::Number(n) => n.clone(),
            AstKind::Symbol(s) => s.clone(),
            AstKind::Neg(x) => format!("(neg {})", show(x)),
            AstKind::Binary(op, x, y) => {
                let op = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                    BinOp::Pow => "^",
                };
                format!("({op} {} {})", show(x), show(y))
            }
            AstKind::Call { name, args, .. } => {
                let mut s = format!("({name}");
                for a in args {
                    s.push(' ');
                    s.push_str(&show(a));
                }
                s.push(')');
                s
            }
        }
    }

    #[test]
    fn valid_inputs() {
        let table = [
            ("2", "2"),
            ("0.5", "0.5"),
            ("9.81", "9.81"),
            ("1e-3", "1e-3"),
            ("2.5E+4", "2.5E+4"),
            ("x", "x"),
            ("_a1", "_a1"),
            ("frame2.theta", "frame2.theta"),
            ("m*r^2", "(* m (^ r 2))"),
            ("(theta1 - theta2)/2", "(/ (- theta1 theta2) 2)"),
            ("frame1.theta - pi/2", "(- frame1.theta (/ pi 2))"),
            ("sin(x)", "(sin x)"),
            ("f(a, b + 1)", "(f a (+ b 1))"),
            ("f()", "(f)"),
            ("-alpha", "(neg alpha)"),
            ("--x", "(neg (neg x))"),
            ("  l \t* 2 ", "(* l 2)"),
            ("sqrt(l^2 + r^2)", "(sqrt (+ (^ l 2) (^ r 2)))"),
            ("((x))", "x"),
        ];
        for (src, want) in table {
            let got = parse(src).unwrap_or_else(|e| panic!("{src:?}: {e:?}"));
            assert_eq!(show(&got), want, "{src:?}");
        }
    }

    #[test]
    fn precedence_and_associativity() {
        let table = [
            ("a + b * c", "(+ a (* b c))"),
            ("a * b + c", "(+ (* a b) c)"),
            ("a - b - c", "(- (- a b) c)"),
            ("a / b / c", "(/ (/ a b) c)"),
            ("a / b * c", "(* (/ a b) c)"),
            ("a ^ b ^ c", "(^ a (^ b c))"),
            ("-x^2", "(neg (^ x 2))"),
            ("x^-2", "(^ x (neg 2))"),
            ("-a*b", "(* (neg a) b)"),
            ("a*-b", "(* a (neg b))"),
            ("a - -b", "(- a (neg b))"),
            ("2*x^3", "(* 2 (^ x 3))"),
            ("(a + b)^2", "(^ (+ a b) 2)"),
            ("-sin(x)^2", "(neg (^ (sin x) 2))"),
        ];
        for (src, want) in table {
            assert_eq!(show(&parse(src).unwrap()), want, "{src:?}");
        }
    }

    #[test]
    fn spans() {
        let src = "m * (r + l)^2";
        let ast = parse(src).unwrap();
        assert_eq!(ast.span, span(0, 13));
        let AstKind::Binary(BinOp::Mul, m, pow) = &ast.kind else {
            panic!("{ast:?}")
        };
        assert_eq!(m.span, span(0, 1));
        assert_eq!(pow.span, span(4, 13));
        let AstKind::Binary(BinOp::Pow, group, two) = &pow.kind else {
            panic!("{pow:?}")
        };
        assert_eq!(group.span, span(4, 11), "parentheses belong to the group");
        assert_eq!(two.span, span(12, 13));
        assert_eq!(
            ast.symbols(),
            vec![("m", span(0, 1)), ("r", span(5, 6)), ("l", span(9, 10))]
        );

        let call = parse(" -cos(frame2.theta)").unwrap();
        assert_eq!(call.span, span(1, 19));
        assert_eq!(call.calls(), vec![("cos", span(2, 5), 1)]);
        assert_eq!(call.symbols(), vec![("frame2.theta", span(6, 18))]);
    }

    fn err(src: &str) -> ParseError {
        match parse(src) {
            Ok(ast) => panic!("{src:?} parsed as {}", show(&ast)),
            Err(e) => e,
        }
    }

    #[test]
    fn unexpected_character() {
        let e = err("m # r");
        assert_eq!(e.message, "unexpected character `#`");
        assert_eq!(e.span, span(2, 3));
        assert!(e.help.is_some());

        let e = err(".5");
        assert_eq!(e.span, span(0, 1));
        assert!(e.help.unwrap().contains("0.5"));

        let e = err("a × b");
        assert_eq!(e.span, span(2, 4), "spans are bytes, the whole character");
    }

    #[test]
    fn unexpected_end() {
        let e = err("m*r^");
        assert_eq!(e.message, "unexpected end of expression after `^`");
        assert_eq!(e.span, span(4, 4));
        assert!(e.help.unwrap().contains("after `^`"));

        let e = err("a + ");
        assert_eq!(e.span, span(4, 4));
        let e = err("-");
        assert_eq!(e.span, span(1, 1));
    }

    #[test]
    fn unclosed_parenthesis() {
        let e = err("2 * (a + b");
        assert_eq!(e.message, "unclosed parenthesis");
        assert_eq!(e.span, span(4, 5), "points at the opening parenthesis");
        assert!(e.help.unwrap().contains(')'));

        let e = err("sin(x");
        assert_eq!(e.span, span(3, 4));
        let e = err("(a (b)");
        assert_eq!(
            e.span,
            span(0, 1),
            "`a (b)` is a call; the first `(` stays open"
        );

        let e = err("(a b)");
        assert_eq!(e.span, span(3, 4));
        assert!(e.message.contains("expected `)`"));
    }

    #[test]
    fn empty_expression() {
        for src in ["", "   "] {
            let e = err(src);
            assert_eq!(e.message, "empty expression");
            assert_eq!(e.span, span(0, src.len()));
            assert!(e.help.unwrap().contains("write an expression"));
        }
    }

    #[test]
    fn trailing_input() {
        let e = err("a b");
        assert_eq!(e.message, "unexpected `b` after the end of the expression");
        assert_eq!(e.span, span(2, 3));
        assert!(e.help.unwrap().contains('*'));

        let e = err("(a))");
        assert_eq!(e.span, span(3, 4));
        assert!(e.help.unwrap().contains("no matching"));
    }

    #[test]
    fn misplaced_tokens() {
        let e = err("*x");
        assert_eq!(e.span, span(0, 1));
        assert_eq!(e.message, "expected a number, name or `(`, found `*`");
        let e = err("+x");
        assert!(e.help.unwrap().contains("unary plus"));
        let e = err("f(a,)");
        assert_eq!(e.span, span(4, 5));
        let e = err("f(a b)");
        assert_eq!(e.span, span(4, 5));
        assert!(e.help.unwrap().contains(','));
    }

    #[test]
    fn malformed_numbers_and_names() {
        let e = err("1.");
        assert_eq!(e.span, span(0, 2));
        assert!(e.help.unwrap().contains("1.0"));
        let e = err("1e");
        assert!(e.help.unwrap().contains("1e-3"));
        let e = err("2x");
        assert_eq!(e.span, span(0, 2));
        assert!(e.help.unwrap().contains("2*x"));
        let e = err("a.b.c");
        assert_eq!(e.span, span(0, 4));
        let e = err("a. b");
        assert_eq!(e.span, span(0, 2));
    }
}
