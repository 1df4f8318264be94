//! Pseudo-arclength continuation of fixed points of a parameter-dependent map, with flip and
//! fold points located on the branch.
//!
//! The map is any `P(x, p)` given as a closure (a walker's Poincare map, or a one-line normal
//! form in a test), so the numerics are testable without a walker. Fixed points solve
//! G(x, p) = P(x, p) - x = 0: n equations in n + 1 unknowns y = (x, p), a curve. Natural
//! continuation (Newton in x at fixed p) fails at a fold, where the branch turns back in p;
//! pseudo-arclength continuation parametrises the curve by its length s instead:
//!
//! - predictor: y_pred = y_i + ds t_i along the unit tangent t_i, the null vector of [G_x G_p];
//! - corrector: Newton on [G(y); t_i . (y - y_pred)] = 0, Jacobian [G_x G_p; t_i^T], which stays
//!   regular through a simple fold;
//! - step: ds grows by 1.5 after a corrector that converged in at most 3 iterations, shrinks by
//!   0.7 after more, and halves after a failure (or a tangent that turned by more than ~25
//!   degrees), down to `ds_min`, where the branch ends with the reason.
//!
//! G_x and G_p are central differences (relative step `fd_step`), as
//! [`crate::analysis::jacobian`] takes them. The multipliers at a branch point are the
//! eigenvalues of D_x P. Two test functions change sign between neighbouring branch points:
//! det(D_x P + I) = prod (lambda + 1) when a real multiplier crosses -1 (a flip; a complex pair
//! contributes |lambda + 1|^2 > 0), and det(D_x P - I) when a real multiplier crosses +1 (a
//! fold, where the parameter turns back, or a branch point). Each change is located by
//! bisection on the chord between the two points: the point at fraction theta of the chord is
//! corrected onto the branch on the hyperplane normal to the chord, and the bracket in theta is
//! halved until the chord is shorter than `locate_tol`.
//!
//! At a flip of P the fixed points of P^2 other than the branch itself start along the flip
//! eigenvector; [`switch_at_flip`] finds one by Newton on P^2 at a parameter just past the flip,
//! from x* +/- delta v, so that branch can be continued in turn.

use nalgebra::{DMatrix, DVector};

/// Why the map could not be evaluated: a kind (e.g. `fell_backward`) and a text.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFailure {
    /// Short machine-readable kind.
    pub kind: String,
    /// What happened, in words.
    pub text: String,
}

/// A parameter-dependent map P(x, p).
pub type Map<'a> = dyn Fn(&DVector<f64>, f64) -> Result<DVector<f64>, MapFailure> + 'a;

/// Settings of the continuation and of the location of special points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArclengthOptions {
    /// Relative central-difference step: h_i = fd_step * max(1, |y_i|).
    pub fd_step: f64,
    /// The corrector has converged when |G|_inf is below this (state units).
    pub tol: f64,
    /// Corrector iterations at most.
    pub max_corrector: usize,
    /// First step: the arclength for which the predictor moves the parameter by `first_dp`.
    pub first_dp: f64,
    /// Largest arclength step, as a multiple of the first.
    pub max_step_factor: f64,
    /// Smallest arclength step, as a fraction of the first, before the branch ends.
    pub min_step_factor: f64,
    /// The branch ends once its parameter leaves [lo, hi] (the point outside is kept).
    pub range: (f64, f64),
    /// Branch points at most.
    pub max_points: usize,
    /// Bisection ends when the bracketing chord is shorter than this (in (x, p) units).
    pub locate_tol: f64,
}

impl Default for ArclengthOptions {
    fn default() -> Self {
        Self {
            fd_step: 1e-6,
            tol: 1e-10,
            max_corrector: 8,
            first_dp: 0.01,
            max_step_factor: 8.0,
            min_step_factor: 1e-4,
            range: (f64::NEG_INFINITY, f64::INFINITY),
            max_points: 2000,
            locate_tol: 1e-10,
        }
    }
}

/// A fixed point on the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct BranchPoint {
    /// The fixed point x.
    pub x: DVector<f64>,
    /// The parameter value.
    pub p: f64,
    /// Arclength from the branch's first point (for a located point, from its bracket's start).
    pub s: f64,
    /// Unit tangent (dx/ds, dp/ds), oriented along the continuation.
    pub tangent: DVector<f64>,
    /// D_x P at the point.
    pub jacobian: DMatrix<f64>,
    /// Eigenvalues of D_x P (re, im), largest modulus first.
    pub multipliers: Vec<(f64, f64)>,
    /// |G(x, p)|_inf.
    pub residual: f64,
}

impl BranchPoint {
    /// det(D_x P + I): changes sign where a real multiplier crosses -1.
    pub fn flip_test(&self) -> f64 {
        let n = self.x.len();
        (&self.jacobian + DMatrix::<f64>::identity(n, n)).determinant()
    }

    /// det(D_x P - I): changes sign where a real multiplier crosses +1.
    pub fn fold_test(&self) -> f64 {
        let n = self.x.len();
        (&self.jacobian - DMatrix::<f64>::identity(n, n)).determinant()
    }

    /// Largest multiplier modulus.
    pub fn max_modulus(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max)
    }

    /// Every multiplier inside the unit circle.
    pub fn stable(&self) -> bool {
        self.max_modulus() < 1.0
    }
}

/// Why a branch ended.
#[derive(Clone, Debug, PartialEq)]
pub enum BranchEnd {
    /// The parameter left the range.
    LeftRange,
    /// `max_points` were computed.
    MaxPoints,
    /// The step shrank below its minimum; the last failure's kind and text.
    StepTooSmall(MapFailure),
}

impl BranchEnd {
    /// Short kind: `left_range`, `max_points` or `step_too_small`.
    pub fn kind(&self) -> &'static str {
        match self {
            BranchEnd::LeftRange => "left_range",
            BranchEnd::MaxPoints => "max_points",
            BranchEnd::StepTooSmall(_) => "step_too_small",
        }
    }
}

impl std::fmt::Display for BranchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BranchEnd::LeftRange => write!(f, "the parameter left the range"),
            BranchEnd::MaxPoints => write!(f, "the largest number of branch points was reached"),
            BranchEnd::StepTooSmall(m) => write!(
                f,
                "the arclength step fell below its minimum ({}: {})",
                m.kind, m.text
            ),
        }
    }
}

/// A continued branch and why it ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// Points in order along the branch.
    pub points: Vec<BranchPoint>,
    /// Why the continuation stopped.
    pub end: BranchEnd,
}

/// Flip (a real multiplier through -1) or fold (through +1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecialKind {
    /// A real multiplier crosses -1: period doubling.
    Flip,
    /// A real multiplier crosses +1: a fold (or branch point).
    Fold,
}

/// A located flip or fold.
#[derive(Clone, Debug, PartialEq)]
pub struct Special {
    /// Which test function changed sign.
    pub kind: SpecialKind,
    /// The branch point there (its multipliers are the located point's).
    pub point: BranchPoint,
    /// Indices of the bracketing branch points.
    pub between: (usize, usize),
}

fn failure(kind: &str, text: impl Into<String>) -> MapFailure {
    MapFailure {
        kind: kind.into(),
        text: text.into(),
    }
}

fn inf_norm(v: &DVector<f64>) -> f64 {
    v.iter().fold(0.0_f64, |m, a| m.max(a.abs()))
}

fn eval(map: &Map, x: &DVector<f64>, p: f64) -> Result<DVector<f64>, MapFailure> {
    let y = map(x, p)?;
    if y.len() != x.len() || !y.iter().all(|v| v.is_finite()) {
        return Err(failure("not_finite", "the map's value is not finite"));
    }
    Ok(y)
}

/// [D_x P, d_p P] at (x, p) by central differences: an n x (n + 1) matrix.
fn jacobian(map: &Map, x: &DVector<f64>, p: f64, fd: f64) -> Result<DMatrix<f64>, MapFailure> {
    let n = x.len();
    let mut j = DMatrix::zeros(n, n + 1);
    for i in 0..=n {
        let v = if i < n { x[i] } else { p };
        let h = fd * v.abs().max(1.0);
        let (mut xp, mut xm, mut pp, mut pm) = (x.clone(), x.clone(), p, p);
        if i < n {
            xp[i] += h;
            xm[i] -= h;
        } else {
            pp += h;
            pm -= h;
        }
        let (a, b) = (eval(map, &xp, pp)?, eval(map, &xm, pm)?);
        j.set_column(i, &((a - b) / (2.0 * h)));
    }
    Ok(j)
}

/// Eigenvalues (re, im), largest modulus first (the multipliers of `walker cycle`).
pub use super::eigenvalues;

/// Solves the bordered system [G_x G_p; c^T] z = rhs (least squares if it is singular).
fn bordered_solve(
    jac: &DMatrix<f64>,
    c: &DVector<f64>,
    rhs: &DVector<f64>,
) -> Option<DVector<f64>> {
    let n = jac.nrows();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a.view_mut((0, 0), (n, n + 1)).copy_from(jac);
    for i in 0..n {
        a[(i, i)] -= 1.0;
    }
    a.set_row(n, &c.transpose());
    if !a.iter().chain(rhs.iter()).all(|v| v.is_finite()) {
        return None;
    }
    if let Some(z) = a.clone().lu().solve(rhs) {
        if z.iter().all(|v| v.is_finite()) {
            return Some(z);
        }
    }
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    svd.solve(rhs, 1e-12 * smax.max(1e-300)).ok()
}

/// The unit tangent at a point with P's Jacobian `jac`, oriented so that t . `along` > 0.
fn tangent(jac: &DMatrix<f64>, along: &DVector<f64>) -> Option<DVector<f64>> {
    let n = jac.nrows();
    let mut rhs = DVector::zeros(n + 1);
    rhs[n] = 1.0;
    let t = bordered_solve(jac, along, &rhs)?;
    let norm = t.norm();
    (norm.is_finite() && norm > 0.0).then(|| t / norm)
}

fn split(y: &DVector<f64>) -> (DVector<f64>, f64) {
    let n = y.len() - 1;
    (y.rows(0, n).into_owned(), y[n])
}

fn join(x: &DVector<f64>, p: f64) -> DVector<f64> {
    let n = x.len();
    DVector::from_fn(n + 1, |i, _| if i < n { x[i] } else { p })
}

/// Newton on [G(y); c . (y - y0)] = 0 from y0: the point of the branch on the hyperplane through
/// y0 normal to c (c = e_p: Newton in x at the fixed parameter y0's p). Returns the point with
/// its Jacobian (not yet its tangent) and the iterations taken.
fn correct(
    map: &Map,
    y0: &DVector<f64>,
    c: &DVector<f64>,
    opts: &ArclengthOptions,
) -> Result<(DVector<f64>, DMatrix<f64>, f64, usize), MapFailure> {
    let n = y0.len() - 1;
    let mut y = y0.clone();
    let mut res = f64::INFINITY;
    for it in 0..=opts.max_corrector {
        let (x, p) = split(&y);
        let g = eval(map, &x, p)? - &x;
        res = inf_norm(&g);
        if res < opts.tol {
            let jac = jacobian(map, &x, p, opts.fd_step)?;
            return Ok((y, jac, res, it));
        }
        if it == opts.max_corrector {
            break;
        }
        let jac = jacobian(map, &x, p, opts.fd_step)?;
        let mut f = DVector::zeros(n + 1);
        f.rows_mut(0, n).copy_from(&g);
        f[n] = c.dot(&(&y - y0));
        let dy = bordered_solve(&jac, c, &f)
            .ok_or_else(|| failure("singular", "the corrector's matrix is singular"))?;
        y -= dy;
    }
    Err(failure(
        "not_converged",
        format!(
            "the corrector did not converge: residual {res:.3e} after {} iterations",
            opts.max_corrector
        ),
    ))
}

fn point(
    y: DVector<f64>,
    jac: DMatrix<f64>,
    residual: f64,
    s: f64,
    t: DVector<f64>,
) -> BranchPoint {
    let n = y.len() - 1;
    let dp = jac.columns(0, n).into_owned();
    let (x, p) = split(&y);
    BranchPoint {
        x,
        p,
        s,
        tangent: t,
        multipliers: eigenvalues(&dp),
        jacobian: dp,
        residual,
    }
}

/// The fixed point of P(., p) near `x0` by Newton at fixed p, with its tangent oriented so that
/// the parameter moves in the direction of `dir` (its sign).
pub fn fixed_point(
    map: &Map,
    x0: &DVector<f64>,
    p: f64,
    dir: f64,
    opts: &ArclengthOptions,
) -> Result<BranchPoint, MapFailure> {
    let n = x0.len();
    let mut ep = DVector::zeros(n + 1);
    ep[n] = 1.0;
    let (y, jac, res, _) = correct(map, &join(x0, p), &ep, opts)?;
    let t = tangent(&jac, &ep)
        .ok_or_else(|| failure("singular", "no tangent: [G_x G_p] is rank deficient"))?;
    let t = if dir < 0.0 { -t } else { t };
    Ok(point(y, jac, res, 0.0, t))
}

/// Continues the branch from `start` (a point from [`fixed_point`]) along its tangent.
/// `progress` is called with each new point's parameter.
pub fn continue_branch(
    map: &Map,
    start: BranchPoint,
    opts: &ArclengthOptions,
    progress: &dyn Fn(f64),
) -> Branch {
    let tp = start.tangent[start.x.len()].abs();
    let ds0 = opts.first_dp / tp.max(1e-3);
    let (ds_min, ds_max) = (ds0 * opts.min_step_factor, ds0 * opts.max_step_factor);
    let mut ds = ds0;
    let mut points = vec![start];
    loop {
        if points.len() >= opts.max_points {
            return Branch {
                points,
                end: BranchEnd::MaxPoints,
            };
        }
        let cur = points.last().expect("a start point");
        let y = join(&cur.x, cur.p);
        let pred = &y + &cur.tangent * ds;
        let step = correct(map, &pred, &cur.tangent, opts).and_then(|(yn, jac, res, it)| {
            let t = tangent(&jac, &cur.tangent)
                .ok_or_else(|| failure("singular", "no tangent at the new point"))?;
            if t.dot(&cur.tangent) < 0.9 {
                return Err(failure("turned", "the tangent turned too far in one step"));
            }
            Ok((point(yn, jac, res, cur.s + ds, t), it))
        });
        match step {
            Ok((pt, it)) => {
                ds = if it <= 3 { ds * 1.5 } else { ds * 0.7 }.min(ds_max);
                let p = pt.p;
                progress(p);
                points.push(pt);
                if !(opts.range.0..=opts.range.1).contains(&p) {
                    return Branch {
                        points,
                        end: BranchEnd::LeftRange,
                    };
                }
            }
            Err(e) => {
                ds *= 0.5;
                if ds < ds_min {
                    return Branch {
                        points,
                        end: BranchEnd::StepTooSmall(e),
                    };
                }
            }
        }
    }
}

fn test_value(kind: SpecialKind, p: &BranchPoint) -> f64 {
    match kind {
        SpecialKind::Flip => p.flip_test(),
        SpecialKind::Fold => p.fold_test(),
    }
}

/// Locates the sign change of `kind`'s test function between branch points `a` and `b` by
/// bisection on their chord.
pub fn locate(
    map: &Map,
    a: &BranchPoint,
    b: &BranchPoint,
    kind: SpecialKind,
    opts: &ArclengthOptions,
) -> Result<BranchPoint, MapFailure> {
    let (ya, yb) = (join(&a.x, a.p), join(&b.x, b.p));
    let chord = &yb - &ya;
    let len = chord.norm();
    let c = &chord / len.max(1e-300);
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let fa = test_value(kind, a);
    let mut best = if test_value(kind, b).abs() < fa.abs() {
        b.clone()
    } else {
        a.clone()
    };
    while (hi - lo) * len > opts.locate_tol && hi - lo > 1e-15 {
        let mid = 0.5 * (lo + hi);
        let y0 = &ya + &chord * mid;
        let (y, jac, res, _) = correct(map, &y0, &c, opts)?;
        let t = tangent(&jac, &a.tangent).unwrap_or_else(|| a.tangent.clone());
        let pt = point(y, jac, res, a.s + mid * len, t);
        if test_value(kind, &pt).signum() == fa.signum() {
            lo = mid;
        } else {
            hi = mid;
        }
        best = pt;
    }
    Ok(best)
}

/// Every flip and fold on a branch, located; a location that fails is left out and its
/// failure returned beside.
pub fn specials(
    map: &Map,
    branch: &Branch,
    opts: &ArclengthOptions,
) -> (Vec<Special>, Vec<MapFailure>) {
    let (mut found, mut failed) = (Vec::new(), Vec::new());
    for i in 1..branch.points.len() {
        let (a, b) = (&branch.points[i - 1], &branch.points[i]);
        for kind in [SpecialKind::Fold, SpecialKind::Flip] {
            let (fa, fb) = (test_value(kind, a), test_value(kind, b));
            if fa * fb < 0.0 {
                match locate(map, a, b, kind, opts) {
                    Ok(point) => found.push(Special {
                        kind,
                        point,
                        between: (i - 1, i),
                    }),
                    Err(e) => failed.push(e),
                }
            }
        }
    }
    (found, failed)
}

/// The eigenvector of D_x P for its real multiplier nearest -1 (the null vector of D_x P + I
/// at a flip), unit length.
pub fn flip_vector(pt: &BranchPoint) -> Option<DVector<f64>> {
    let n = pt.x.len();
    let lam = pt
        .multipliers
        .iter()
        .filter(|(re, im)| im.abs() <= 1e-8 * re.abs().max(1.0))
        .map(|(re, _)| *re)
        .min_by(|a, b| (a + 1.0).abs().total_cmp(&(b + 1.0).abs()))?;
    let a = &pt.jacobian - DMatrix::<f64>::identity(n, n) * lam;
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    let svd = a.svd(false, true);
    let vt = svd.v_t?;
    let k = svd.singular_values.imin();
    Some(vt.row(k).transpose().into_owned().normalize())
}

/// How [`switch_at_flip`] looks for the doubled branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch<'a> {
    /// Distance in p from the flip at which Newton runs.
    pub dp: f64,
    /// The side of the flip tried first (its sign), then the other.
    pub dir: f64,
    /// Displacements along the flip eigenvector tried, each with both signs.
    pub deltas: &'a [f64],
    /// A point counts as off the branch when |P(x) - x|_inf exceeds this.
    pub distinct: f64,
}

/// Whether the fixed point `pt` of `map2`, found `dp` past the flip `at`, lies on the branch born
/// there: followed to a quarter of the distance, its distance to the flip's fixed point shrinks
/// (like sqrt(|p - p*|) on the born branch, by about half) rather than staying (another family
/// of fixed points of P^2, which a flip also leaves in reach of Newton).
fn born_at(
    map2: &Map,
    pt: &BranchPoint,
    at: &BranchPoint,
    dp: f64,
    opts: &ArclengthOptions,
) -> bool {
    let d1 = inf_norm(&(&pt.x - &at.x));
    match fixed_point(map2, &pt.x, at.p + 0.25 * dp, dp, opts) {
        Ok(q) => inf_norm(&(&q.x - &at.x)) < 0.8 * d1,
        Err(_) => false,
    }
}

/// A fixed point of `map2` (P applied twice, or P^k twice) off the branch of `map1` (P), near
/// the flip `at` of `map1`: Newton at p = at.p +/- `dp` (first the side `dir` points to) from
/// at.x +/- delta v for each delta, v the flip eigenvector; a point counts when it is not a fixed
/// point of `map1` and it lies on the branch born at the flip (see `born_at`). Its tangent points
/// away from the flip in p.
pub fn switch_at_flip(
    map1: &Map,
    map2: &Map,
    at: &BranchPoint,
    sw: &Switch,
    opts: &ArclengthOptions,
) -> Result<BranchPoint, MapFailure> {
    let v = flip_vector(at).ok_or_else(|| failure("no_flip_vector", "no real multiplier"))?;
    let mut last = failure("not_found", "no start gave a fixed point off the branch");
    let side = if sw.dir < 0.0 { -1.0 } else { 1.0 };
    for s in [side, -side] {
        let p = at.p + s * sw.dp;
        for &d in sw.deltas {
            for sign in [1.0, -1.0] {
                let x0 = &at.x + &v * (sign * d);
                match fixed_point(map2, &x0, p, s, opts) {
                    Ok(pt) => {
                        let away = inf_norm(&(eval(map1, &pt.x, pt.p)? - &pt.x));
                        if away <= sw.distinct {
                            last = failure(
                                "returned_to_branch",
                                "Newton on the doubled map returned to the branch",
                            );
                        } else if born_at(map2, &pt, at, s * sw.dp, opts) {
                            return Ok(pt);
                        } else {
                            last = failure(
                                "not_connected",
                                "the doubled map's fixed point found does not shrink onto the flip",
                            );
                        }
                    }
                    Err(e) => last = e,
                }
            }
        }
    }
    Err(last)
}

#[cfg(test)]
#[path = "arclength_tests.rs"]
mod tests;
