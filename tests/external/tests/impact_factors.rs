//! A 5-link chain whose flat Xi is past the default derivation budget
//! (`models/impact_chain5.toml`): its generated `impact_map` solves the printed null-space
//! factors `M+ Xi = B` at run time, and must give what the run-time solve of the whole
//! constraint form `[M J^T; J 0]` gives (`impact_numeric`), in pre-impact states near the posture
//! and at the posture itself.

use walker_external::impact_chain5 as chain;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-10 * 1f64.max(a.abs()).max(b.abs())
}

/// A pre-impact state near the posture (q = +-alpha alternating), each angle moved by `dq`
/// [rad], with rates `w` [rad/s].
fn state(alpha: f64, dq: &[f64; 5], w: &[f64; 5]) -> chain::State {
    let mut x = [0.0; 10];
    for i in 0..5 {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        x[i] = sign * alpha + dq[i];
        x[i + 5] = w[i];
    }
    x
}

#[test]
fn the_factored_impact_map_is_the_constraint_form_solve() {
    let p = chain::Params::default();
    for k in 0..20 {
        let kf = k as f64;
        let alpha = 0.1 + 0.015 * kf;
        let dq = [0.01 * kf.sin(), -0.02, 0.03 * kf.cos(), 0.0, -0.01 * kf];
        let w = [1.0 + 0.1 * kf, -0.5, 0.3 * kf.sin(), 0.8, -0.2 * kf];
        let x = state(alpha, &dq, &w);
        let post = chain::impact(&p, &x);
        let numeric = chain::impact_numeric(&p, &x).expect("a regular constraint form");
        for i in 0..10 {
            assert!(
                post[i].is_finite() && close(post[i], numeric[i]),
                "post-impact state [{i}] at {x:?}: factored {} vs constraint form {}",
                post[i],
                numeric[i]
            );
        }
        // At the posture: Xi(alpha) (solved from the same factors) against the constraint form
        // at the posture's coordinates, column by column.
        let xp = state(alpha, &[0.0; 5], &[0.0; 5]);
        let xi = chain::impact_map_posture(&p, &[alpha]);
        for j in 0..5 {
            let mut unit = xp;
            unit[5 + j] = 1.0;
            let col = chain::impact_numeric(&p, &unit).expect("regular");
            for i in 0..5 {
                assert!(
                    close(xi[i][j], col[5 + i]),
                    "Xi(alpha = {alpha})[{i}][{j}]: {} vs {}",
                    xi[i][j],
                    col[5 + i]
                );
            }
        }
    }
}
