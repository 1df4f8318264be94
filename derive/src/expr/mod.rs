//! The expression engine: a canonical form for the trigonometric rational functions that
//! walker dynamics are made of.
//!
//! Why our own: Symbolica's licence forbids our use, and egg or exmex give no canonical form. We
//! need equal expressions to print identically (so snapshots show only real changes), products
//! of sines and cosines to simplify, and `cos(theta1 - theta2)` to become `cos(2*alpha)` once the
//! impact posture is substituted. Writing every angle inside `sin`/`cos` as a phase `e^{i theta}`
//! turns trigonometric polynomials into Laurent polynomials over Q(i) ([`poly`]): a Fourier form
//! in which equality is equality of term maps. Rational functions ([`rational`]) keep a factored
//! denominator and cancel the factors that divide the numerator.
//!
//! Sharing: the canonical sum-of-monomials form does not swell the way expression trees do, and
//! equal subterms are equal values. Atom arguments (`sqrt(u)`) are hash-consed: equal arguments
//! share one allocation. The emitter hash-conses the trigonometric factors, powers and atoms of a
//! function into `let` bindings, so each is computed once.
//!
//! Scale (what keeps a dozen-body walker within a second): coefficients are machine-integer
//! fractions that promote to big rationals only on overflow ([`q`]); symbol names are interned,
//! compared by pointer and by a packed prefix ([`name`]); sums of many terms are normalised once
//! ([`Expr::sum`]); a modular certificate skips the exact gcd of polynomials that share no factor,
//! the common case ([`coprime`]); polynomial matrices are solved fraction-free
//! ([`Matrix::solve_fraction_free`]); and every symbolic step of an impact runs under a work
//! budget ([`budget`]) so that no model can stall the build. The canonical expanded form is kept
//! for every intermediate (it is what makes equal expressions equal values and zero tests
//! exact); an arena of hash-consed nodes would save memory on large trees, but the profile of
//! the derivations we ship put the cost in coefficient arithmetic, name comparison and needless
//! copies, which these address without changing a printed equation.
//!
//! Pieces: [`ast`] (parsed form), `parse` (text -> ast), [`mod@from_ast`] (ast -> canonical),
//! [`calculus`] (d/dx, substitution, limits), [`display`]/[`mod@print`] (text and LaTeX),
//! [`eval`] (numbers), [`matrix`] (exact linear algebra).

pub mod ast;
pub mod budget;
pub mod calculus;
pub mod coeff;
pub mod coprime;
pub mod display;
pub mod eval;
pub mod from_ast;
pub mod gcd;
pub mod matrix;
pub mod name;
pub mod parse;
pub mod poly;
pub mod print;
pub mod q;
pub mod rational;
pub mod trig;

pub use from_ast::{from_ast, ExprError};
pub use matrix::Matrix;
pub use print::Style;
pub use rational::Expr;
