//! Parsed model expressions, before symbols are resolved: the interface between the
//! parser (`parse.rs`) and the algebra (`canon.rs`).

/// Byte range `start..end` inside the expression's source string.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// Byte offset of the first byte.
    pub start: usize,
    /// Byte offset one past the last byte.
    pub end: usize,
}

/// Binary operators of the model expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`.
    Div,
    /// `^`, right-associative; the exponent must be an integer or a half-integer constant.
    Pow,
}

/// One node of a parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub enum AstKind {
    /// A decimal literal exactly as written (`9.81`, `2`, `1e-3`); converted to an exact rational later.
    Number(String),
    /// A name: a parameter, coordinate, velocity (`theta1_dot`), descriptor, `pi`, or a dotted
    /// extended coordinate of a body (`frame2.theta`, `frame2.x`, `frame2.z`).
    Symbol(String),
    /// Unary minus.
    Neg(Box<Ast>),
    /// `left op right`.
    Binary(BinOp, Box<Ast>, Box<Ast>),
    /// A function call `name(args)`; `name_span` covers the name only.
    Call {
        /// The function's name (`sin`, `cos`, `sqrt`, ...).
        name: String,
        /// Byte range of the name alone.
        name_span: Span,
        /// The arguments, in order.
        args: Vec<Ast>,
    },
}

/// A parsed expression with its source span.
#[derive(Clone, Debug, PartialEq)]
pub struct Ast {
    /// What the node is.
    pub kind: AstKind,
    /// Where the expression is in its source string.
    pub span: Span,
}

impl Ast {
    /// Every symbol the expression names, with its span, in source order.
    pub fn symbols(&self) -> Vec<(&str, Span)> {
        let mut out = Vec::new();
        self.visit(&mut |a| {
            if let AstKind::Symbol(s) = &a.kind {
                out.push((s.as_str(), a.span));
            }
        });
        out
    }

    /// Every function call's name, span and argument count, in source order.
    pub fn calls(&self) -> Vec<(&str, Span, usize)> {
        let mut out = Vec::new();
        self.visit(&mut |a| {
            if let AstKind::Call {
                name,
                name_span,
                args,
            } = &a.kind
            {
                out.push((name.as_str(), *name_span, args.len()));
            }
        });
        out
    }

    /// The expression evaluated as plain f64 arithmetic, as it reads (no canonical form):
    /// what a person copying a printed equation computes. `pi` needs no value; `None` when a
    /// symbol has none, a number does not parse, or a function is not `sin`, `cos`, `sqrt`.
    pub fn eval_f64(&self, value: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
        Some(match &self.kind {
            AstKind::Number(s) => s.parse().ok()?,
            AstKind::Symbol(s) if s == "pi" => std::f64::consts::PI,
            AstKind::Symbol(s) => value(s)?,
            AstKind::Neg(x) => -x.eval_f64(value)?,
            AstKind::Binary(op, x, y) => {
                let (x, y) = (x.eval_f64(value)?, y.eval_f64(value)?);
                match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    BinOp::Mul => x * y,
                    BinOp::Div => x / y,
                    BinOp::Pow => x.powf(y),
                }
            }
            AstKind::Call { name, args, .. } if args.len() == 1 => {
                let x = args[0].eval_f64(value)?;
                match name.as_str() {
                    "sin" => x.sin(),
                    "cos" => x.cos(),
                    "sqrt" => x.sqrt(),
                    _ => return None,
                }
            }
            AstKind::Call { .. } => return None,
        })
    }

    fn visit<'a>(&'a self, f: &mut impl FnMut(&'a Ast)) {
        f(self);
        match &self.kind {
            AstKind::Number(_) | AstKind::Symbol(_) => {}
            AstKind::Neg(a) => a.visit(f),
            AstKind::Binary(_, a, b) => {
                a.visit(f);
                b.visit(f);
            }
            AstKind::Call { args, .. } => args.iter().for_each(|a| a.visit(f)),
        }
    }
}
