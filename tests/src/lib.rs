//! Shared helpers for the integration tests: a seeded generator, tolerances, a small dense solver,
//! and loading the workspace's models.

use std::path::PathBuf;

pub mod alloc_count;
pub mod cli;
pub mod grid;
pub mod reference;
pub use reference::reference;
pub mod telescopic;
pub mod temp;
pub use temp::{TempDir, TempFile};

/// xorshift64* : a tiny seeded generator, so every test sees the same "random" points.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// Uniform integer in lo..=hi.
    pub fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next_u64() % ((hi - lo + 1) as u64)) as i64
    }
}

/// `|a - b| <= tol * max(1, |a|, |b|)`: relative for large values, absolute near zero.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
}

/// Asserts [`close`] with a message naming the quantity and the point.
#[track_caller]
pub fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        close(a, b, tol),
        "{what}: {a:e} vs {b:e} (difference {:e}, tolerance {tol:e})",
        (a - b).abs()
    );
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting; `None` if singular.
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() < 1e-300 {
            return None;
        }
        a.swap(piv, col);
        b.swap(piv, col);
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            let pivot_row = a[col].clone();
            for (x, p) in a[r][col..n].iter_mut().zip(&pivot_row[col..n]) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    Some(x)
}

/// The compass gait of models/compass_gait.toml swept over its slope gamma [rad] on `grid`, one
/// curve in memory (no points file), with the sweep's default options.
pub fn compass_gait_slope_sweep(grid: walker_sim::sweep::Grid) -> walker_sim::sweep::CurveResult {
    let curve = walker_sim::sweep::Curve {
        label: "compass".into(),
        param: "gamma".into(),
        grid,
        settings: vec![],
    };
    walker_sim::sweep::run_curve(
        &walker_generated::compass_gait::DEFAULT,
        &curve,
        &walker_sim::sweep::SweepOptions::default(),
        None,
        &walker_sim::progress::NoProgress,
    )
    .expect("a sweep in memory")
}

/// A simulator state from its components (panics beyond `walker_sim::model::MAX_STATE`).
pub fn state(v: &[f64]) -> walker_sim::model::State {
    walker_sim::model::State::from_slice(v).expect("a state within MAX_STATE")
}

/// The rigid crossed-frames walker's state `[theta1, theta2, theta1', theta2']` in floating
/// coordinates (x, z, theta1, theta2 and their rates): the stance tip at the origin, the hub at
/// l (sin theta1, cos theta1), spoke length `l` \[m\].
pub fn floating(l: f64, s: &[f64]) -> walker_sim::model::State {
    let (t1, t2, w1, w2) = (s[0], s[1], s[2], s[3]);
    state(&[
        l * t1.sin(),
        l * t1.cos(),
        t1,
        t2,
        l * w1 * t1.cos(),
        -l * w1 * t1.sin(),
        w1,
        w2,
    ])
}

/// Path of a model file in the workspace's `models/`.
pub fn model_file(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../models")
        .join(format!("{name}.toml"))
}

/// Loads and derives a workspace model; panics with the error's text.
pub fn equations(name: &str) -> walker_derive::Equations {
    let model = walker_derive::model::load(&model_file(name))
        .unwrap_or_else(|e| panic!("loading {name}: {e}"));
    walker_derive::derive_equations(&model).unwrap_or_else(|e| panic!("deriving {name}: {e}"))
}

/// The matrix as one line per entry, `NAME[i][j] = text`, for snapshots read term by term.
pub fn entries(
    name: &str,
    m: &walker_derive::expr::Matrix,
    st: walker_derive::expr::Style,
) -> String {
    let mut s = String::new();
    for i in 0..m.rows {
        for j in 0..m.cols {
            let e = m.get(i, j);
            let t = match st {
                walker_derive::expr::Style::Text => e.to_text(),
                walker_derive::expr::Style::Latex => e.to_latex(),
            };
            s.push_str(&format!("{name}[{i}][{j}] = {t}\n"));
        }
    }
    s
}

/// An evaluator for [`walker_derive::expr::Expr::eval`] from name-value pairs.
pub fn values<'a>(pairs: &'a [(&'a str, f64)]) -> impl Fn(&str) -> Option<f64> + 'a {
    move |s| pairs.iter().find(|(n, _)| *n == s).map(|(_, v)| *v)
}

/// Random crossed-frames parameters (m in [0.5, 2] kg, l in [0.5, 1.5] m, r in [0.05, 1] m,
/// eta in [0, 0.5] N m s/rad, phi in [0, 0.5] rad); `I = m r^2` through `r`.
pub fn crossed_frames_params(rng: &mut Rng) -> walker_generated::crossed_frames::Params {
    walker_generated::crossed_frames::Params {
        m: rng.range(0.5, 2.0),
        l: rng.range(0.5, 1.5),
        r: rng.range(0.05, 1.0),
        eta: rng.range(0.0, 0.5),
        phi: rng.range(0.0, 0.5),
        g: 9.81,
    }
}

/// Random compass-gait parameters (m in [0.5, 10] kg, mh in [0.5, 20] kg, a and b in [0.1, 1] m,
/// gamma in [0, 0.2] rad).
pub fn compass_gait_params(rng: &mut Rng) -> walker_generated::compass_gait::Params {
    walker_generated::compass_gait::Params {
        m: rng.range(0.5, 10.0),
        mh: rng.range(0.5, 20.0),
        a: rng.range(0.1, 1.0),
        b: rng.range(0.1, 1.0),
        g: 9.81,
        gamma: rng.range(0.0, 0.2),
    }
}
