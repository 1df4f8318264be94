//! Every model's symbolic impact map against the run-time solve of the same constraint form.
//!
//! For each model file in `models/` and in `derive/tests/models/` (walkers written from the
//! format docs alone, `slip_cart` among them), at seeded random parameters (defaults +-10%) and
//! states near the impact posture, with every derived expression printed and read back as plain
//! f64 arithmetic (what a person copying `walker derive` and the emitted Rust compute):
//!
//! - the symbolic Xi and impulse of the heel strike and of every transition's reset (a knee
//!   strike) equal an f64 solve of `[M J^T; J 0] [q'+; lambda] = [M J_phi; 0]`
//!   built from the derived M-bar, J_I, J_phi and dR/dq (eq. 8-9, 14), whose `q'+` satisfies
//!   `J_I q'+ = 0`;
//! - Xi at the impact posture equals that solve at the posture's coordinates (where Xi(theta-)
//!   ran past the budget, Xi(alpha) is solved at the posture: by the floating-base form of
//!   `derive/src/derive/floating_base.rs`, as the kneed walker's maps and the lowered-budget
//!   `impact_chain3` fixture are, which the list at the end requires to be checked);
//! - where the flat Xi was past the budget, its printed null-space factors solve to it:
//!   `M+^-1 B` equals that solve, in every pre-impact state and at the posture (the
//!   `impact_chain5` fixture, whose flat Xi(alpha) would print hundreds of kilobytes);
//! - the extended form carries the stance motion's kinetic energy: `J_phi^T M-bar J_phi = M`;
//! - the symbolic post-impact coordinates `R(phi(theta))` equal `R` at the numeric `phi(theta)`;
//! - each printed limit `lim_{p -> 0} Xi` is what Xi at the posture approaches as `p` shrinks;
//! - every canonical form is a real expression (zero imaginary part) and prints as itself: a
//!   non-real form prints as something plausible that is another function, which is how
//!   slip_cart's `cos(alpha0 - pi/2)` printed as `sin(alpha0)` and its Xi came out near 4e10.
//!
//! Tolerance: 1e-8 relative to the largest entry of each compared matrix (or absolute, below 1).
//! Both sides are f64 evaluations of exact expressions (a few ulps each) and, on the numeric side,
//! an LU solve with partial pivoting of at most 20 unknowns; slip_cart's 1e-9 kg token mass sits
//! only in blocks that pivoting on J_I's unit entries eliminates. Measured: the solves agree to
//! 3e-15 and the limits at `p` = 1e-9 of its value to 7e-11 (the O(p) remainder), so 1e-8 is
//! far from rounding while a wrong map fails by orders of magnitude (slip_cart's by 3e10).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;
use walker_derive::derive::Impact;
use walker_derive::expr::ast::Ast;
use walker_derive::expr::{parse::parse_with, Expr, Matrix};
use walker_derive::model::Limits;
use walker_derive::model::{load, ParameterValue};
use walker_derive::{derive_equations, Equations};

const TOL: f64 = 1e-8;
/// Samples per model.
const SAMPLES: usize = 12;

/// xorshift64*: seeded, so every run sees the same points.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn unit(&mut self) -> f64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

fn model_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in [root.join("../models"), root.join("tests/models")] {
        let mut here: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
        here.sort();
        files.extend(here);
    }
    files
}

/// Values of every symbol at one point: parameters, coordinates, descriptors.
type Point = BTreeMap<String, f64>;
/// A numeric matrix, row by row.
type Rows = Vec<Vec<f64>>;

/// A printed expression evaluated as plain f64 arithmetic, as a person copying it out of
/// `walker derive` (and the emitted Rust, which prints the same form) computes it.
fn eval_ast(a: &Ast, at: &Point) -> f64 {
    a.eval_f64(&|s| at.get(s).copied())
        .unwrap_or_else(|| panic!("a printed expression that does not evaluate: {a:?}"))
}

/// A derived matrix with its printed entries read back.
struct Printed {
    what: String,
    exact: Matrix,
    text: Vec<Ast>,
}

impl Printed {
    fn new(what: &str, exact: &Matrix) -> Self {
        let read_back = Limits {
            depth: usize::MAX,
            ..Limits::default()
        };
        let text = exact
            .data
            .iter()
            .map(|e| {
                let t = e.to_text();
                // The floating-base maps (the kneed walker's) are sums of hundreds of terms,
                // each `+` one level of the model files' depth limit: read back without it.
                parse_with(&t, &read_back)
                    .unwrap_or_else(|err| panic!("{what}: printed `{t}` does not parse: {err}"))
            })
            .collect();
        Printed {
            what: what.into(),
            exact: exact.clone(),
            text,
        }
    }
    fn column(what: &str, v: &[Expr]) -> Self {
        Printed::new(what, &Matrix::column(v.to_vec()))
    }
    /// The printed entries' values.
    fn at(&self, at: &Point) -> Vec<Vec<f64>> {
        let c = self.exact.cols;
        (0..self.exact.rows)
            .map(|i| {
                (0..c)
                    .map(|j| eval_ast(&self.text[i * c + j], at))
                    .collect()
            })
            .collect()
    }
    /// The canonical form is a real expression (zero imaginary part up to rounding) and the
    /// printed text is the same function.
    fn check_forms(&self, at: &Point) {
        let c = self.exact.cols;
        for (k, e) in self.exact.data.iter().enumerate() {
            let (re, im) = e
                .eval_complex(&|s| at.get(s).copied())
                .unwrap_or_else(|| panic!("{}: a symbol without a value", self.what));
            let at_text = eval_ast(&self.text[k], at);
            let (i, j) = (k / c, k % c);
            let scale = re.abs().max(1.0);
            assert!(
                im.abs() <= TOL * scale,
                "{}[{i}][{j}] is not a real expression: {re:e} + {im:e} i at {at:?}\n  prints as {}",
                self.what,
                e.to_text()
            );
            assert!(
                (at_text - re).abs() <= TOL * scale,
                "{}[{i}][{j}] prints as a different function: printed {at_text:e}, canonical {re:e} at {at:?}\n  prints as {}",
                self.what,
                e.to_text()
            );
        }
    }
}

/// Parameters scaled by a random factor in [0.9, 1.1] around their defaults; derived parameters
/// from their expressions (in declaration order, repeated until all are known).
fn parameters(eq: &Equations, rng: &mut Rng) -> Point {
    let mut at = Point::new();
    for p in &eq.parameters {
        if let Some(v) = p.value {
            at.insert(p.name.clone(), v * rng.range(0.9, 1.1));
        }
    }
    for _ in 0..eq.parameters.len() {
        for p in &eq.parameters {
            if let Some(d) = &p.derived {
                if let Some(v) = d.eval(&|s| at.get(s).copied()) {
                    at.insert(p.name.clone(), v);
                }
            }
        }
    }
    at
}

/// `a x = b` for a matrix `b` of right-hand sides, by LU with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let n = a.len();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .expect("a row");
        assert!(
            a[piv][col] != 0.0,
            "the numeric constraint form is singular"
        );
        a.swap(piv, col);
        b.swap(piv, col);
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            if f == 0.0 {
                continue;
            }
            let (pa, pb) = (a[col].clone(), b[col].clone());
            for (x, p) in a[r][col..].iter_mut().zip(&pa[col..]) {
                *x -= f * p;
            }
            for (x, p) in b[r].iter_mut().zip(&pb) {
                *x -= f * p;
            }
        }
    }
    for col in (0..n).rev() {
        for j in 0..b[col].len() {
            let s: f64 = (col + 1..n).map(|k| a[col][k] * b[k][j]).sum();
            b[col][j] = (b[col][j] - s) / a[col][col];
        }
    }
    b
}

fn matmul(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    a.iter()
        .map(|row| {
            (0..b[0].len())
                .map(|j| row.iter().zip(b).map(|(x, bk)| x * bk[j]).sum())
                .collect()
        })
        .collect()
}

#[track_caller]
fn assert_matrix_close(sym: &[Vec<f64>], num: &[Vec<f64>], what: &str) {
    let scale = num
        .iter()
        .chain(sym)
        .flatten()
        .fold(1f64, |s, x| s.max(x.abs()));
    for (i, (rs, rn)) in sym.iter().zip(num).enumerate() {
        for (j, (s, n)) in rs.iter().zip(rn).enumerate() {
            assert!(
                (s - n).abs() <= TOL * scale,
                "{what}[{i}][{j}]: symbolic {s:e} vs numeric {n:e} (scale {scale:e})\n  symbolic {sym:?}\n  numeric  {num:?}"
            );
        }
    }
}

/// One model's impact quantities, printed and read back once.
struct Forms {
    name: String,
    n: usize,
    /// Extended coordinate names (`frame1.x`, ...).
    extended: Vec<String>,
    /// The stance mass matrix M(theta) (eq. 3).
    stance_mass_matrix: Printed,
    mass_matrix: Printed,
    constraint_jacobian: Printed,
    stance_jacobian: Printed,
    relabel_jacobian: Printed,
    /// Xi(theta-) and the impulse; `None` where the derivation skipped them (past its budget).
    xi: Option<Printed>,
    impulse: Option<Printed>,
    stance_map: Printed,
    relabel: Printed,
    relabel_stance: Printed,
    posture: Printed,
    /// The coordinates the posture gives, in `posture`'s order.
    posture_names: Vec<String>,
    xi_posture: Option<Printed>,
    /// The null-space factors `(M+, B)` of `M+ Xi = B` in every pre-impact state and at the
    /// posture, where the flat Xi was past the budget.
    xi_factors: Option<(Printed, Printed)>,
    xi_posture_factors: Option<(Printed, Printed)>,
    /// `lim_{p -> 0} Xi` for each inertia parameter `p`.
    limits: Vec<(String, Printed)>,
    /// Per coordinate: a ground anchor (its row of M is the unit row of `q_a'' = 0`, not
    /// kinetic energy).
    anchors: Vec<bool>,
    /// No impulse: Xi is dR/dq J_phi (`reset = "continuous"`).
    continuous: bool,
    /// The striking contact's place (`strike.x`, `strike.z` of the relabel).
    strike_point: Printed,
}

impl Forms {
    /// The forms of the plastic impact `imp` of `eq` (its heel strike, or a transition's reset,
    /// named `label`).
    fn new(eq: &Equations, imp: &Impact, label: &str) -> Self {
        let ext = &imp.extended;
        let name = |what: &str| format!("{}{label}: {what}", eq.name);
        let posture: Vec<Expr> = imp.posture.iter().map(|(_, e)| e.clone()).collect();
        Forms {
            name: format!("{}{label}", eq.name),
            n: eq.coordinates.len(),
            anchors: eq.anchors.clone(),
            continuous: imp.continuous,
            strike_point: {
                let c = eq
                    .contacts
                    .iter()
                    .find(|c| c.name == imp.strike)
                    .expect("a contact");
                Printed::new(
                    &name("strike point"),
                    &Matrix::column(vec![c.x.clone(), c.z.clone()]),
                )
            },
            extended: ext.coordinates.clone(),
            stance_mass_matrix: Printed::new(&name("M"), &eq.mass_matrix),
            mass_matrix: Printed::new(&name("M-bar"), &ext.mass_matrix_stance),
            constraint_jacobian: Printed::new(&name("J_I"), &ext.constraint_jacobian_stance),
            stance_jacobian: Printed::new(&name("J_phi"), &ext.stance_jacobian),
            relabel_jacobian: Printed::new(&name("dR/dq"), &ext.relabel_jacobian_stance),
            xi: imp.xi.as_ref().map(|m| Printed::new(&name("Xi"), m)),
            impulse: imp
                .impulse
                .as_ref()
                .map(|m| Printed::new(&name("impulse"), m)),
            stance_map: Printed::column(&name("phi"), &ext.stance_map),
            relabel: Printed::column(&name("R"), &ext.relabel),
            relabel_stance: Printed::column(&name("R(phi)"), &imp.relabel_stance),
            posture: Printed::column(&name("posture"), &posture),
            posture_names: imp.posture.iter().map(|(q, _)| q.clone()).collect(),
            xi_posture: imp
                .xi_posture
                .as_ref()
                .map(|m| Printed::new(&name("Xi at the posture"), m)),
            xi_factors: imp.xi_factors.as_ref().map(|f| {
                (
                    Printed::new(&name("M+"), &f.mass_after),
                    Printed::new(&name("B"), &f.momentum),
                )
            }),
            xi_posture_factors: imp.xi_posture_factors.as_ref().map(|f| {
                (
                    Printed::new(&name("M+ at the posture"), &f.mass_after),
                    Printed::new(&name("B at the posture"), &f.momentum),
                )
            }),
            limits: imp
                .xi_limits
                .iter()
                .map(|(p, m)| {
                    (
                        p.clone(),
                        Printed::new(&name(&format!("lim {p} -> 0 Xi")), m),
                    )
                })
                .collect(),
        }
    }

    /// The run-time solve of the per-body constraint form at one point: `(Xi, lambda)` per
    /// unit theta'-, with `J_I q'+ = 0` checked.
    fn numeric(&self, at: &Point) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let (xi, impulse, _) = self.numeric_with_velocities(at);
        (xi, impulse)
    }

    /// [`Forms::numeric`] with the post-impact extended velocities `q'+` per unit theta'-.
    fn numeric_with_velocities(&self, at: &Point) -> (Rows, Rows, Rows) {
        let name = &self.name;
        let n = self.n;
        let m = self.mass_matrix.at(at);
        let j = self.constraint_jacobian.at(at);
        let jphi = self.stance_jacobian.at(at);
        let dr = self.relabel_jacobian.at(at);
        let (big_n, rows) = (m.len(), j.len());
        if self.continuous {
            // No impulse: the extended velocities go through, theta'+ = dR/dq J_phi theta'-.
            return (matmul(&dr, &jphi), vec![vec![0.0; n]; rows], jphi);
        }
        // [M J^T; J 0] [q'+; lambda] = [M J_phi; 0], one column per stance velocity (eq. 8-9).
        let size = big_n + rows;
        let mut a = vec![vec![0.0; size]; size];
        for r in 0..big_n {
            a[r][..big_n].copy_from_slice(&m[r]);
        }
        for r in 0..rows {
            for c in 0..big_n {
                a[big_n + r][c] = j[r][c];
                a[c][big_n + r] = j[r][c];
            }
        }
        let mut rhs = matmul(&m, &jphi);
        rhs.resize(size, vec![0.0; n]);
        let sol = solve(a, rhs);
        let qplus = sol[..big_n].to_vec();
        let impulse = sol[big_n..].to_vec();
        // The solve itself: the constraints hold after impact.
        let jq = matmul(&j, &qplus);
        assert_matrix_close(&jq, &vec![vec![0.0; n]; rows], &format!("{name}: J_I q'+"));
        // Xi = dR/dq q'+ (eq. 14).
        (matmul(&dr, &qplus), impulse, qplus)
    }

    /// The checks listed in the module doc, at one point.
    fn check(&self, at: &Point) {
        let name = &self.name;
        let n = self.n;
        let m = self.mass_matrix.at(at);
        let jphi = self.stance_jacobian.at(at);
        // The extended form sees the stance motion's kinetic energy: J_phi^T M-bar J_phi = M.
        let jphi_t: Vec<Vec<f64>> = (0..n)
            .map(|c| jphi.iter().map(|r| r[c]).collect())
            .collect();
        // (An anchor's unit row of M is q_a'' = 0, no kinetic energy: compared without it.)
        let mut stance_m = self.stance_mass_matrix.at(at);
        for (i, row) in stance_m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                if self.anchors[i] || self.anchors[j] {
                    *v = 0.0;
                }
            }
        }
        assert_matrix_close(
            &matmul(&jphi_t, &matmul(&m, &jphi)),
            &stance_m,
            &format!("{name}: J_phi^T M-bar J_phi vs M at {at:?}"),
        );
        let (xi, impulse) = self.numeric(at);
        if let Some(sym) = &self.xi {
            assert_matrix_close(&sym.at(at), &xi, &format!("{name}: Xi at {at:?}"));
        }
        if let Some((mp, b)) = &self.xi_factors {
            assert_matrix_close(
                &solve(mp.at(at), b.at(at)),
                &xi,
                &format!("{name}: M+^-1 B at {at:?}"),
            );
            // M+ is the post-impact mass matrix: Xi^T M+ Xi = q'+^T M-bar q'+ (twice the
            // kinetic energy after the impact, per unit theta'- squared).
            let (_, _, qplus) = self.numeric_with_velocities(at);
            let t = |a: &[Vec<f64>]| -> Vec<Vec<f64>> {
                (0..a[0].len())
                    .map(|c| a.iter().map(|r| r[c]).collect())
                    .collect()
            };
            assert_matrix_close(
                &matmul(&t(&xi), &matmul(&mp.at(at), &xi)),
                &matmul(&t(&qplus), &matmul(&m, &qplus)),
                &format!(
                    "{name}: Xi^T M+ Xi against the kinetic energy after the impact at {at:?}"
                ),
            );
            mp.check_forms(at);
            b.check_forms(at);
        }
        if let Some(sym) = &self.impulse {
            assert_matrix_close(&sym.at(at), &impulse, &format!("{name}: impulse at {at:?}"));
        }
        // theta+ = R(phi(theta)): the symbolic composition against R at the numeric phi(theta).
        let mut ext_at = at.clone();
        for (q, v) in self.extended.iter().zip(self.stance_map.at(at)) {
            ext_at.insert(q.clone(), v[0]);
        }
        for (q, v) in ["strike.x", "strike.z"]
            .iter()
            .zip(self.strike_point.at(at))
        {
            ext_at.insert(q.to_string(), v[0]);
        }
        assert_matrix_close(
            &self.relabel_stance.at(at),
            &self.relabel.at(&ext_at),
            &format!("{name}: theta+ at {at:?}"),
        );
        // Every form is real and prints as itself.
        for p in [
            &self.stance_mass_matrix,
            &self.mass_matrix,
            &self.constraint_jacobian,
            &self.stance_jacobian,
            &self.relabel_jacobian,
            &self.stance_map,
            &self.relabel_stance,
        ]
        .into_iter()
        .chain(&self.xi)
        .chain(&self.impulse)
        {
            p.check_forms(at);
        }
        self.relabel.check_forms(&ext_at);
    }

    /// Xi at the posture (eq. 15) against the run-time solve at the posture's coordinates: the
    /// check of a Xi(alpha) solved at the posture where Xi(theta-) was skipped (the
    /// floating-base solve), and of the substitution where it was not.
    fn check_posture(&self, at: &Point) {
        let mut here = at.clone();
        for (q, v) in self.posture_names.iter().zip(self.posture.at(at)) {
            here.insert(q.clone(), v[0]);
        }
        if let Some(xi_posture) = &self.xi_posture {
            let (xi, _) = self.numeric(&here);
            assert_matrix_close(
                &xi_posture.at(at),
                &xi,
                &format!("{}: Xi at the posture at {here:?}", self.name),
            );
        }
        // The factors at the posture: M+(alpha)^-1 B(alpha) is the solve there.
        if let Some((mp, b)) = &self.xi_posture_factors {
            let (xi, _) = self.numeric(&here);
            assert_matrix_close(
                &solve(mp.at(at), b.at(at)),
                &xi,
                &format!("{}: M+^-1 B at the posture at {here:?}", self.name),
            );
            mp.check_forms(at);
            b.check_forms(at);
        }
    }

    /// `lim_{p -> 0} Xi` against Xi at the posture with `p` a 1e-9 fraction of its value. Xi is
    /// rational in `p`, so the remainder is O(1e-9) times a ratio of the model's inertias (below
    /// 1e3 here): well inside the tolerance, while a wrong limit is off by O(1).
    fn check_limits(&self, at: &Point) {
        let Some(xi_posture) = &self.xi_posture else {
            return;
        };
        xi_posture.check_forms(at);
        for (p, lim) in &self.limits {
            let mut small = at.clone();
            *small.get_mut(p).expect("an inertia parameter") *= 1e-9;
            assert_matrix_close(
                &xi_posture.at(&small),
                &lim.at(&small),
                &format!("{}: lim {p} -> 0 Xi at {small:?}", self.name),
            );
            lim.check_forms(&small);
        }
    }
}

#[test]
fn every_models_impact_map_matches_the_numeric_constraint_solve() {
    let mut checked = Vec::new();
    for (k, file) in model_files().iter().enumerate() {
        let stem = file.file_stem().unwrap().to_string_lossy().to_string();
        let t = Instant::now();
        let mut model = load(file).unwrap_or_else(|e| panic!("{e}"));
        // A parameter declared `limit = 0` (simplest_walker's beta) is given a finite value
        // here: the extended form's identities hold for the model at that value, whereas at the
        // limit the stance rows are rescaled and the constraint form is singular (its limit is
        // checked against the paper's in tests/tests/simplest_walker.rs).
        for p in &mut model.parameters {
            if matches!(p.value, ParameterValue::Limit(_)) {
                p.value = ParameterValue::Value(0.1);
            }
        }
        let eq = derive_equations(&model).unwrap_or_else(|e| panic!("{e}"));
        let Some(imp) = &eq.impact else {
            eprintln!("{stem}: no impact");
            continue;
        };
        let forms = Forms::new(&eq, imp, "");
        // Each transition's reset (a knee strike: the stance contact kept pinned, a joint locked),
        // checked at the same points.
        let resets: Vec<Forms> = eq
            .transitions
            .iter()
            .filter_map(|t| Some(Forms::new(&eq, t.reset.as_ref()?, &format!(" {}", t.name))))
            .collect();
        let mut rng = Rng::new(1 + k as u64);
        for _ in 0..SAMPLES {
            let mut at = parameters(&eq, &mut rng);
            // The posture from descriptors of a few tenths (these walkers' half inter-leg angles
            // [rad] and touchdown positions [m]), then each coordinate moved by up to 0.05.
            for d in &eq.descriptors {
                at.insert(d.name.clone(), rng.range(0.15, 0.4));
            }
            forms.posture.check_forms(&at);
            let mut near = at.clone();
            for ((q, _), v) in imp.posture.iter().zip(forms.posture.at(&at)) {
                near.insert(q.clone(), v[0] + rng.range(-0.05, 0.05));
            }
            forms.check(&near);
            forms.check_limits(&at);
            forms.check_posture(&at);
            for r in &resets {
                r.check(&near);
            }
        }
        let plastic = eq.transitions.iter().filter(|t| t.reset.is_some());
        for (r, t) in resets.iter().zip(plastic) {
            if r.xi.is_some() {
                checked.push(format!("{stem} {}", t.name));
            }
        }
        eprintln!("{stem}: derived and checked in {:.2?}", t.elapsed());
        for s in &imp.skipped {
            eprintln!(
                "{stem}: the derivation skipped the {} (not checked)",
                s.step
            );
        }
        if forms.xi_posture.is_some() {
            checked.push(format!("{stem} at the posture"));
        }
        if forms.xi_factors.is_some() {
            checked.push(format!("{stem} factors"));
        }
        if forms.xi_posture_factors.is_some() {
            checked.push(format!("{stem} factors at the posture"));
        }
        if forms.xi.is_some() {
            checked.push(stem);
        }
    }
    for must in [
        "compass_gait",
        "crossed_frames",
        "rimless_wheel",
        "slip_cart",
        "kneed_lumped",
        "kneed_lumped knee_strike",
        // Solved in the floating-base form (the per-body solve runs past the budget).
        "kneed_walker",
        "kneed_walker knee_strike",
        "kneed_walker at the posture",
        "impact_chain3 at the posture",
        // Xi past the budget, its null-space factors M+ Xi = B within it.
        "impact_chain3 factors",
        "impact_chain5 factors",
        "impact_chain5 factors at the posture",
    ] {
        assert!(
            checked.iter().any(|s| s == must),
            "{must}'s symbolic Xi was not checked"
        );
    }
}
