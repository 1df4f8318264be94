//! A model whose derivation budget skips every symbolic impact step
//! (`models/compass_gait_numeric.toml`, `[limits] derivation_budget = 1`): its generated code
//! solves the constraint form at run time, and must give what the symbolic derivation of the same
//! model gives (walker-generated's `compass_gait`).

use walker_external::compass_gait_numeric as numeric;
use walker_generated::compass_gait as symbolic;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-10 * 1f64.max(a.abs()).max(b.abs())
}

#[test]
fn run_time_impact_steps_agree_with_the_symbolic_ones() {
    let (pn, ps) = (numeric::Params::default(), symbolic::Params::default());
    for k in 0..20 {
        let alpha = 0.1 + 0.015 * k as f64;
        let (w1, w2) = (1.0 + 0.1 * k as f64, -0.5 + 0.07 * k as f64);
        let x = [alpha, -alpha, w1, w2];
        let (a, b) = (numeric::impact_map(&pn, &x), symbolic::impact_map(&ps, &x));
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    close(a[i][j], b[i][j]),
                    "Xi[{i}][{j}]: {} vs {}",
                    a[i][j],
                    b[i][j]
                );
            }
        }
        let (la, lb) = (numeric::impulse(&pn, &x), symbolic::impulse(&ps, &x));
        for (r, (u, v)) in la.iter().zip(&lb).enumerate() {
            assert!(close(*u, *v), "impulse row {r}: {u} vs {v}");
        }
        let (ya, yb) = (numeric::impact(&pn, &x), symbolic::impact(&ps, &x));
        for i in 0..4 {
            assert!(
                close(ya[i], yb[i]),
                "post-impact state [{i}]: {} vs {}",
                ya[i],
                yb[i]
            );
        }
        let d = [alpha];
        let (pa, pb) = (
            numeric::impact_map_posture(&pn, &d),
            symbolic::impact_map_posture(&ps, &d),
        );
        for i in 0..2 {
            for j in 0..2 {
                assert!(close(pa[i][j], pb[i][j]), "Xi(alpha)[{i}][{j}]");
            }
        }
        let nu = w2 / w1;
        let (ea, eb) = (
            numeric::energy_loss(&pn, &d, nu),
            symbolic::energy_loss(&ps, &d, nu),
        );
        assert!(close(ea, eb), "eps: {ea} vs {eb}");
    }
}
