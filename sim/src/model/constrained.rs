//! The constrained dynamics of a closed loop (loaded telescopic spokes), solved at run time.
//!
//! With the phase's mass matrix M (n x n), its forcing f = S u - c - g, and L constraints
//! C(q) = 0 with Jacobian J (L x n) and `J' q'`, the accelerations and multipliers solve
//!
//! ```text
//! [M J^T; J 0] [q''; lambda] = [f; -J' q' - 2 w J q' - w^2 C]
//! ```
//!
//! (so the constraint forces on the walker are `-J^T lambda`)
//!
//! where the last two terms are Baumgarte's drift control: along the flow `C'' + 2 w C' + w^2 C
//! = 0`, so a drift from rounding or integration error decays at the rate `w` instead of growing
//! (on the constraint manifold they vanish, and the motion is the exact constrained one). The
//! system, at most 24 x 24 (16 coordinates, 8 constraints), is solved whole by Gaussian
//! elimination with partial pivoting on the stack, nothing allocated (written here rather
//! than with nalgebra's LU, whose fixed sizes cannot be the sum `N + L` of two const
//! generics on stable Rust). The generated phase code calls it with its own M, f, J.

/// Most loaded spokes (constraint rows) of one phase.
pub const MAX_CONSTRAINTS: usize = 8;

const CAP: usize = super::MAX_DOF + MAX_CONSTRAINTS;

/// The drift control's rate w \[1/s\]: a drift decays like `exp(-w t)` (critically damped). 20
/// 1/s is slow beside the spoke springs (sqrt(k / m) is about 30 to 140 1/s for the
/// telescopic walker's k of 1000 to 20000 N/m and 1 kg frames), so it adds no stiffness the
/// integrator would feel, and fast beside a step (about 1 s).
pub const DRIFT_RATE: f64 = 20.0;

/// `(q'', lambda)` of the constrained dynamics, from M, f, J and `[J' q', J q', C]` (see the
/// module doc); `None` where the system `[M J^T; J 0]` is singular (to rounding) or not
/// finite.
pub fn accelerations<const N: usize, const L: usize>(
    m: &[[f64; N]; N],
    f: &[f64; N],
    j: &[[f64; N]; L],
    [bias, rate, value]: [&[f64; L]; 3],
) -> Option<([f64; N], [f64; L])> {
    const { assert!(N + L <= CAP, "too many coordinates and constraints") };
    let size = N + L;
    let mut a = [[0.0; CAP]; CAP];
    let mut b = [0.0; CAP];
    for r in 0..N {
        a[r][..N].copy_from_slice(&m[r]);
        for (c, row) in j.iter().enumerate() {
            a[r][N + c] = row[r];
        }
        b[r] = f[r];
    }
    let w = DRIFT_RATE;
    for (c, row) in j.iter().enumerate() {
        a[N + c][..N].copy_from_slice(row);
        b[N + c] = -bias[c] - 2.0 * w * rate[c] - w * w * value[c];
    }
    solve_in_place(&mut a, &mut b, size)?;
    Some((
        core::array::from_fn(|r| b[r]),
        core::array::from_fn(|r| b[N + r]),
    ))
}

/// The least correction of `v` (n values) that makes `J v = r` for the L rows of `j`:
/// `v -= J^T (J J^T)^-1 (J v - r)`. With `r = C(q) - J q` it is a Gauss-Newton step of the
/// positions onto `C(q) = 0`; with `r = 0` the velocities' projection onto `J q' = 0`. `false`
/// (and `v` unchanged) where `J J^T` is singular.
pub fn least_correction<const N: usize, const L: usize>(
    j: &[[f64; N]; L],
    r: &[f64; L],
    v: &mut [f64; N],
) -> bool {
    const { assert!(L <= CAP, "too many constraints") };
    let mut a = [[0.0; CAP]; CAP];
    let mut b = [0.0; CAP];
    for (k, row) in j.iter().enumerate() {
        for (c, other) in j.iter().enumerate() {
            a[k][c] = row.iter().zip(other).map(|(x, y)| x * y).sum();
        }
        b[k] = row.iter().zip(v.iter()).map(|(x, y)| x * y).sum::<f64>() - r[k];
    }
    if solve_in_place(&mut a, &mut b, L).is_none() {
        return false;
    }
    for (i, vi) in v.iter_mut().enumerate() {
        *vi -= (0..L).map(|k| j[k][i] * b[k]).sum::<f64>();
    }
    true
}

/// `x = [q; q']` (2n values) moved onto the constraint manifold `C(q) = 0`, `J q' = 0` from the
/// rows `rows(q)` = (J, C): a few Gauss-Newton steps of the positions, then the velocities
/// projected. Used where a phase with pinned contacts starts (a guess or a perturbed start off
/// the manifold would otherwise be pulled back by the drift control, an artificial motion).
pub fn onto_manifold<const N: usize, const L: usize>(
    x: &mut [f64],
    rows: impl Fn(&[f64]) -> ([[f64; N]; L], [f64; L]),
) {
    let mut q = [0.0; N];
    q.copy_from_slice(&x[..N]);
    for _ in 0..8 {
        let (j, c) = rows(x);
        // J dq = -C: r = J q - C.
        let r: [f64; L] =
            core::array::from_fn(|k| j[k].iter().zip(&q).map(|(a, b)| a * b).sum::<f64>() - c[k]);
        if c.iter().all(|c| c.abs() < 1e-15) || !least_correction(&j, &r, &mut q) {
            break;
        }
        x[..N].copy_from_slice(&q);
    }
    let (j, _) = rows(x);
    let mut v = [0.0; N];
    v.copy_from_slice(&x[N..2 * N]);
    if least_correction(&j, &[0.0; L], &mut v) {
        x[N..2 * N].copy_from_slice(&v);
    }
}

/// Gaussian elimination with partial pivoting on the leading `size` block (the system is
/// symmetric indefinite, so it pivots); `b` becomes the solution. `None` if a pivot is below
/// 1e-13 of the largest entry or anything is not finite.
fn solve_in_place(a: &mut [[f64; CAP]; CAP], b: &mut [f64; CAP], size: usize) -> Option<()> {
    let scale = (0..size)
        .flat_map(|r| a[r][..size].iter().map(|v| v.abs()))
        .fold(0.0, f64::max);
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    for k in 0..size {
        let p = (k..size).max_by(|&x, &y| a[x][k].abs().total_cmp(&a[y][k].abs()))?;
        if a[p][k].abs() <= 1e-13 * scale {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        let (pivot_row, rest) = a.split_at_mut(k + 1);
        let pivot = &pivot_row[k];
        for (i, row) in rest[..size - k - 1].iter_mut().enumerate() {
            let l = row[k] / pivot[k];
            if l != 0.0 {
                for (x, p) in row[k..size].iter_mut().zip(&pivot[k..size]) {
                    *x -= l * p;
                }
                b[k + 1 + i] -= l * b[k];
            }
        }
    }
    for k in (0..size).rev() {
        let s: f64 = (k + 1..size).map(|c| a[k][c] * b[c]).sum();
        b[k] = (b[k] - s) / a[k][k];
    }
    b[..size].iter().all(|v| v.is_finite()).then_some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit point mass in the plane under gravity, held on the circle x^2 + z^2 = 1 (a
    /// pendulum): at (1, 0) at rest, gravity -z, the multiplier carries no load and q'' is
    /// straight down; moving at speed v on the circle at (0, -1), the centripetal acceleration v^2
    /// points up, and lambda makes it.
    #[test]
    fn pendulum_on_its_circle() {
        let m = [[1.0, 0.0], [0.0, 1.0]];
        let f = [0.0, -9.81];
        // C = (x^2 + z^2 - 1) / 2: J = [x, z], J' q' = x'^2 + z'^2.
        let (qdd, lambda) = accelerations(&m, &f, &[[1.0, 0.0]], [&[0.0], &[0.0], &[0.0]]).unwrap();
        assert!((qdd[0]).abs() < 1e-15 && (qdd[1] + 9.81).abs() < 1e-15 && lambda[0].abs() < 1e-15);
        let v = 2.0;
        let (qdd, lambda) =
            accelerations(&m, &f, &[[0.0, -1.0]], [&[v * v], &[0.0], &[0.0]]).unwrap();
        assert!((qdd[1] - v * v).abs() < 1e-12, "{qdd:?}");
        // The rod's force on the mass, -J^T lambda = (0, lambda), is up: 9.81 + v^2 along +z.
        assert!((lambda[0] - (9.81 + v * v)).abs() < 1e-12, "{lambda:?}");
        // Drift: off the circle by C = 0.1 at rest, the control pulls back at -w^2 C.
        let (qdd, _) =
            accelerations(&m, &[0.0, 0.0], &[[1.0, 0.0]], [&[0.0], &[0.0], &[0.1]]).unwrap();
        assert!((qdd[0] + DRIFT_RATE * DRIFT_RATE * 0.1).abs() < 1e-12);
    }

    /// A point held on the circle x^2 + z^2 = 1 by C = (x^2 + z^2 - 1)/2: from (1.2, 0.1) moving
    /// (0.3, 1), it lands on the circle with its velocity tangent to it.
    #[test]
    fn onto_the_circle() {
        let mut x = [1.2, 0.1, 0.3, 1.0];
        let rows = |x: &[f64]| ([[x[0], x[1]]], [(x[0] * x[0] + x[1] * x[1] - 1.0) / 2.0]);
        onto_manifold::<2, 1>(&mut x, rows);
        assert!((x[0].hypot(x[1]) - 1.0).abs() < 1e-14, "{x:?}");
        assert!((x[0] * x[2] + x[1] * x[3]).abs() < 1e-14, "{x:?}");
        // The least correction keeps the tangential part: (0.3, 1) less its radial part.
        let (u, w) = (x[0], x[1]);
        let tangential = -0.3 * w + 1.0 * u;
        assert!((x[2] + tangential * w).abs() < 1e-12 && (x[3] - tangential * u).abs() < 1e-12);
    }

    #[test]
    fn singular_is_none() {
        let m = [[1.0, 0.0], [0.0, 1.0]];
        let j = [[1.0, 0.0], [2.0, 0.0]];
        assert!(accelerations(&m, &[0.0; 2], &j, [&[0.0; 2], &[0.0; 2], &[0.0; 2]]).is_none());
    }
}
