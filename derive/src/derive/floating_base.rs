//! The impact map in the tree's own coordinates with a floating base: the same map as the
//! per-body extended form of `impact.rs`, from a much smaller system.
//!
//! The per-body form gives every body free planar coordinates and holds the tree together with
//! two pin rows per joint: for five bodies that is 14 coordinates and 12 constraint rows, and its
//! symbolic solve runs past the derivation budget (the kneed walker, the N >= 4 impact chains).
//! Yet the pins are satisfied identically by the tree kinematics. Let the root point move:
//! `q_f = (x0, z0, theta_1..theta_n)`, each body's centre of mass at `(x0, z0) + c_b(theta)`
//! (`c_b` the stance kinematics, whose root point is the origin) and its angle `a_b(theta)`. Then
//!
//! ```text
//! M_f = sum_b m_b Jc_b^T Jc_b + I_b Ja_b^T Ja_b,   Jc_b = [I_2 | dc_b/dtheta],  Ja_b = [0 0 | da_b/dtheta]
//! J   = the striking contact's velocity [I_2 | dp/dtheta] and each lock's relative angle rate
//! ```
//!
//! and the plastic impact on the velocities `q_f' = Z u` that satisfy `J q_f' = 0` (a basis from
//! `[J; S] Z = [0; I]`, `S` the relabelling's rows or unit rows of coordinates) is
//! `Z^T M_f Z u+ = Z^T M_f q_f'-` with `q_f'- = (0, 0, theta'-)`: one `(n - locks)`-square
//! fraction-free solve, and `theta'+ = dR/dq dphi_f/dq_f Z u+`.
//!
//! It is the same map exactly when the two forms allow the same motions: every body rigid (no
//! local point that depends on the coordinates), and the tree's coordinates turning the bodies
//! that have an angle in the per-body form as freely as that form's welds leave them (as many
//! coordinates as angled bodies less welds; `M_f` singular otherwise, which the solve reports as
//! `None`). The caller keeps the per-body form for printing (the paper's M-bar and J_I) and for
//! the run-time solve, and uses this solve where the per-body one runs past the budget: for
//! Xi(theta-) only where the per-body solve needed its projector form (welds, locks; without them
//! it is the null-space solve of the same n x n post-impact mass matrix and gains nothing here),
//! for Xi at the posture first, the per-body solve taking what is left of the budget; the test
//! `derive/tests/impact_vs_numeric.rs` checks it against the per-body run-time solve.
//!
//! Only Xi comes from here: the per-body impulse (every joint's, which this form never sees) would
//! follow from the momentum balance over det M+, but for the kneed walker that is 36 entries of
//! hundreds of terms each, 1.6 MB of generated Rust against 0.2 MB for the whole rest of the
//! model (measured), for a quantity that is only reported; it stays with the run-time solve
//! (printed as skipped).

use super::kinematics::BodyKinematics;
use crate::expr::{Expr, Matrix};
use std::collections::BTreeMap;

/// What the floating-base solve needs besides the stance kinematics.
pub(crate) struct FloatingBase<'a> {
    /// Stance coordinates theta.
    pub coordinates: &'a [String],
    /// Every body's stance kinematics (root point at the origin).
    pub bodies: &'a [BodyKinematics],
    /// The contact pinned through the impact: (body, point).
    pub contact: (&'a str, &'a str),
    /// Locked joints: the two bodies whose relative angle rate is 0 after the impact.
    pub locks: Vec<(&'a str, &'a str)>,
    /// dR/dq at the stance (n x N): the relabelling in the per-body coordinates.
    pub relabel_jacobian: &'a Matrix,
    /// d phi / d theta (N x n): the per-body coordinates' rates in the stance motion.
    pub stance_jacobian: &'a Matrix,
    /// Indices of the per-body x coordinates (each followed by its z).
    pub x_rows: Vec<usize>,
}

/// d e / d theta_j for each coordinate.
fn gradient(e: &Expr, coordinates: &[String]) -> Vec<Expr> {
    coordinates.iter().map(|q| e.diff(q)).collect()
}

impl FloatingBase<'_> {
    /// Whether every body is rigid (no local point moves with the coordinates), the condition
    /// for the per-body form to freeze nothing this form would move.
    pub fn rigid(&self) -> bool {
        self.bodies.iter().all(|b| {
            b.local.values().all(|p| {
                p.iter()
                    .all(|c| !c.symbols().iter().any(|s| self.coordinates.contains(s)))
            })
        })
    }

    fn body(&self, name: &str) -> &BodyKinematics {
        self.bodies
            .iter()
            .find(|b| b.name == name)
            .expect("validated: body exists")
    }

    /// M_f (n+2 square) from the kinetic energy of the tree with its root point free.
    fn mass_matrix(&self) -> Matrix {
        let n = self.coordinates.len();
        let size = n + 2;
        let mut m = Matrix::zeros(size, size);
        for b in self.bodies {
            let mut jc = Matrix::zeros(2, size);
            for k in 0..2 {
                jc.set(k, k, Expr::one());
                for (j, d) in gradient(&b.com[k], self.coordinates)
                    .into_iter()
                    .enumerate()
                {
                    jc.set(k, 2 + j, d);
                }
            }
            let mut part = jc.transpose().mul(&jc).map(|e| e.mul(&b.mass));
            if !b.inertia.is_zero() {
                let mut ja = Matrix::zeros(1, size);
                for (j, d) in gradient(&b.angle, self.coordinates).into_iter().enumerate() {
                    ja.set(0, 2 + j, d);
                }
                part = part.add(&ja.transpose().mul(&ja).map(|e| e.mul(&b.inertia)));
            }
            m = m.add(&part);
        }
        m
    }

    /// J: the contact's velocity (2 rows), then each lock's relative angle rate.
    fn constraints(&self) -> Matrix {
        let n = self.coordinates.len();
        let mut rows: Vec<Vec<Expr>> = Vec::new();
        let (cb, cp) = self.contact;
        let tip = self
            .body(cb)
            .point(cp)
            .expect("validated: contact point exists");
        for k in 0..2 {
            let mut row = vec![Expr::zero(); 2];
            row[k] = Expr::one();
            row.extend(gradient(&tip[k], self.coordinates));
            rows.push(row);
        }
        for &(a, b) in &self.locks {
            let rel = self.body(b).angle.sub(&self.body(a).angle);
            let mut row = vec![Expr::zero(); 2];
            row.extend(gradient(&rel, self.coordinates));
            rows.push(row);
        }
        let mut j = Matrix::zeros(rows.len(), n + 2);
        for (r, row) in rows.into_iter().enumerate() {
            for (c, e) in row.into_iter().enumerate() {
                j.set(r, c, e);
            }
        }
        j
    }

    /// dphi_f / dq_f (N x n+2): the per-body coordinates' rates in the floating-base motion, the
    /// base velocity moving every body's x and z alike.
    fn per_body_jacobian(&self) -> Matrix {
        let (big_n, n) = (self.stance_jacobian.rows, self.coordinates.len());
        let mut d = Matrix::zeros(big_n, n + 2);
        for i in 0..big_n {
            for j in 0..n {
                d.set(i, 2 + j, self.stance_jacobian.get(i, j).clone());
            }
        }
        for &x in &self.x_rows {
            d.set(x, 0, Expr::one());
            d.set(x + 1, 1, Expr::one());
        }
        d
    }

    /// A basis `Z` of the velocities with `J q_f' = 0`, and whether its coordinates `u` are the
    /// relabelled rates theta'+ themselves (S = dR_f) rather than some theta'_j (S unit rows).
    fn null_space(&self, j: &Matrix, drf: &Matrix) -> Option<(Matrix, bool)> {
        let (m, size, n) = (j.rows, j.cols, self.coordinates.len());
        let basis = |s: &Matrix| -> Option<Matrix> {
            let d = s.rows;
            let mut square = Matrix::zeros(size, size);
            let mut rhs = Matrix::zeros(size, d);
            for c in 0..size {
                for r in 0..m {
                    square.set(r, c, j.get(r, c).clone());
                }
                for r in 0..d {
                    square.set(m + r, c, s.get(r, c).clone());
                }
            }
            for r in 0..d {
                rhs.set(m + r, r, Expr::one());
            }
            square.solve(&rhs)
        };
        if m + n == size {
            if let Some(z) = basis(drf) {
                return Some((z, true));
            }
        }
        // Unit rows of n - locks coordinates: the first choice (in coordinate order) that
        // completes J to a nonsingular square.
        let d = size.checked_sub(m)?;
        let mut pick: Vec<usize> = (0..d).collect();
        loop {
            let mut s = Matrix::zeros(d, size);
            for (r, &c) in pick.iter().enumerate() {
                s.set(r, 2 + c, Expr::one());
            }
            if let Some(z) = basis(&s) {
                return Some((z, false));
            }
            // The next combination of d out of n coordinates.
            let mut i = d;
            loop {
                if i == 0 {
                    return None;
                }
                i -= 1;
                if pick[i] < n - d + i {
                    break;
                }
            }
            pick[i] += 1;
            for k in i + 1..d {
                pick[k] = pick[k - 1] + 1;
            }
        }
    }

    /// Xi(theta-) (n x n, reduced), or `None` where the system is singular (the forms do not
    /// match).
    /// With `at`, every matrix is first taken at that substitution (the impact posture
    /// theta(alpha)).
    pub fn solve(&self, at: Option<&BTreeMap<String, Expr>>) -> Option<Matrix> {
        let n = self.coordinates.len();
        let here = |m: Matrix| match at {
            Some(at) => m.try_map(|e| e.subst(at)).ok(),
            None => Some(m),
        };
        let mf = here(self.mass_matrix())?;
        let j = here(self.constraints())?;
        let dphi = here(self.per_body_jacobian())?;
        let drf = here(self.relabel_jacobian.clone())?.mul(&dphi);
        let (z, relabelled) = self.null_space(&j, &drf)?;
        let mut before = Matrix::zeros(n + 2, n);
        for i in 0..n {
            before.set(2 + i, i, Expr::one());
        }
        let mz = mf.mul(&z);
        let m_plus = z.transpose().mul(&mz);
        let b = mz.transpose().mul(&before);
        let (y, det) = m_plus.solve_fraction_free(&b)?;
        let over = |m: Matrix| m.try_map(|e| e.div(&det).ok_or(())).ok();
        let xi = if relabelled {
            over(y.clone())?
        } else {
            over(drf.mul(&z).mul(&y))?
        };
        Some(xi.map(Expr::reduced))
    }
}
