//! The continuation on maps whose fixed points, folds and flips are known in closed form.
//!
//! x -> x + mu - x^2 has the fixed points x = +/- sqrt(mu) (for mu >= 0) with multiplier 1 - 2x:
//! a fold at mu = 0 (x = 0, multiplier +1) and a flip at mu = 1 (x = 1, multiplier -1). Its
//! 2-cycle {1 +/- sqrt(mu - 1)} has the multiplier (1 - 2x)(1 - 2y) = 5 - 4 mu, which is -1 at
//! mu = 1.5. A second coordinate y -> y/2 + x/5 makes it two-dimensional with a coupling, so
//! the bordered systems and eigenvectors are not scalars: the fixed points have y = 0.4 x.

use super::*;

fn quad(v: &DVector<f64>, mu: f64) -> Result<DVector<f64>, MapFailure> {
    let x = v[0];
    Ok(DVector::from_vec(vec![
        x + mu - x * x,
        0.5 * v[1] + 0.2 * x,
    ]))
}

fn twice(v: &DVector<f64>, mu: f64) -> Result<DVector<f64>, MapFailure> {
    quad(&quad(v, mu)?, mu)
}

fn opts(range: (f64, f64)) -> ArclengthOptions {
    ArclengthOptions {
        first_dp: 0.05,
        range,
        ..ArclengthOptions::default()
    }
}

fn branch() -> (Branch, ArclengthOptions) {
    let o = opts((-0.1, 1.2));
    // From x = -0.5 at mu = 0.25 towards smaller mu: through the fold onto x > 0.
    let start = DVector::from_vec(vec![-0.45, 0.0]);
    let p0 = fixed_point(&quad, &start, 0.25, -1.0, &o).unwrap();
    assert!((p0.x[0] + 0.5).abs() < 1e-9 && (p0.x[1] + 0.2).abs() < 1e-9);
    (continue_branch(&quad, p0, &o, &|_| {}), o)
}

#[test]
fn the_branch_passes_the_fold_and_ends_past_the_range() {
    let (b, _) = branch();
    assert_eq!(b.end, BranchEnd::LeftRange);
    for pt in &b.points {
        // Every point is a fixed point: mu = x^2, y = 0.4 x.
        assert!((pt.p - pt.x[0] * pt.x[0]).abs() < 1e-9, "{pt:?}");
        assert!((pt.x[1] - 0.4 * pt.x[0]).abs() < 1e-9);
    }
    let last = b.points.last().unwrap();
    assert!(last.x[0] > 1.0 && last.p > 1.2, "{last:?}");
    assert!(b.points.iter().any(|p| p.x[0] < -0.1));
}

#[test]
fn the_fold_and_the_flip_are_located_to_1e_8() {
    let (b, o) = branch();
    let (sp, failed) = specials(&quad, &b, &o);
    assert!(failed.is_empty(), "{failed:?}");
    let folds: Vec<&Special> = sp.iter().filter(|s| s.kind == SpecialKind::Fold).collect();
    let flips: Vec<&Special> = sp.iter().filter(|s| s.kind == SpecialKind::Flip).collect();
    assert_eq!((folds.len(), flips.len()), (1, 1), "{sp:?}");
    let fold = &folds[0].point;
    assert!(fold.p.abs() < 1e-8, "fold at mu = {}", fold.p);
    assert!(fold.x[0].abs() < 1e-4, "fold at x = {}", fold.x[0]);
    let m = fold
        .multipliers
        .iter()
        .map(|m| m.0)
        .fold(f64::NAN, f64::max);
    assert!((m - 1.0).abs() < 1e-4, "{:?}", fold.multipliers);
    let flip = &flips[0].point;
    assert!((flip.p - 1.0).abs() < 1e-8, "flip at mu = {}", flip.p);
    let m = flip
        .multipliers
        .iter()
        .map(|m| m.0)
        .fold(f64::NAN, f64::min);
    assert!((m + 1.0).abs() < 1e-6, "{:?}", flip.multipliers);
}

#[test]
fn branch_switching_at_the_flip_finds_the_2_cycle_and_its_flip() {
    let (b, o) = branch();
    let (sp, _) = specials(&quad, &b, &o);
    let flip = sp.iter().find(|s| s.kind == SpecialKind::Flip).unwrap();
    let v = flip_vector(&flip.point).unwrap();
    // The flip eigenvector of [[-1, 0], [0.2, 0.5]] for -1 is along (1, -2/15).
    assert!((v[1] / v[0] + 2.0 / 15.0).abs() < 1e-6, "{v:?}");
    let sw = Switch {
        dp: 0.01,
        dir: 1.0,
        deltas: &[0.1, 0.03],
        distinct: 1e-6,
    };
    let o2 = opts((1.0, 1.7));
    let start = switch_at_flip(&quad, &twice, &flip.point, &sw, &o2).unwrap();
    // On the 2-cycle: x = 1 +/- sqrt(mu - 1), just past the flip.
    assert!(start.p > 1.0);
    assert!(((start.x[0] - 1.0).abs() - (start.p - 1.0).sqrt()).abs() < 1e-8);
    let b2 = continue_branch(&twice, start, &o2, &|_| {});
    assert_eq!(b2.end, BranchEnd::LeftRange);
    let (sp2, failed) = specials(&twice, &b2, &o2);
    assert!(failed.is_empty(), "{failed:?}");
    let flips: Vec<f64> = sp2
        .iter()
        .filter(|s| s.kind == SpecialKind::Flip)
        .map(|s| s.point.p)
        .collect();
    assert_eq!(flips.len(), 1, "{sp2:?}");
    assert!(
        (flips[0] - 1.5).abs() < 1e-8,
        "period-4 flip at {}",
        flips[0]
    );
}

#[test]
fn a_map_that_fails_ends_the_branch_with_its_reason() {
    let fails = |v: &DVector<f64>, mu: f64| {
        if mu > 0.5 {
            Err(MapFailure {
                kind: "fell_forward".into(),
                text: "test".into(),
            })
        } else {
            quad(v, mu)
        }
    };
    let o = opts((-1.0, 2.0));
    let p0 = fixed_point(&fails, &DVector::from_vec(vec![-0.5, -0.2]), 0.25, 1.0, &o).unwrap();
    let b = continue_branch(&fails, p0, &o, &|_| {});
    match &b.end {
        BranchEnd::StepTooSmall(f) => assert_eq!(f.kind, "fell_forward"),
        e => panic!("{e:?}"),
    }
    assert!(b.points.iter().all(|p| p.p <= 0.5));
    let nan = |v: &DVector<f64>, _: f64| Ok(v * f64::NAN);
    let e = fixed_point(&nan, &DVector::from_vec(vec![0.0, 0.0]), 0.0, 1.0, &o).unwrap_err();
    assert_eq!(e.kind, "not_finite");
}

#[test]
fn branch_switching_tried_first_on_the_side_without_a_2_cycle_finds_the_other() {
    let (b, o) = branch();
    let (sp, _) = specials(&quad, &b, &o);
    let flip = sp.iter().find(|s| s.kind == SpecialKind::Flip).unwrap();
    // Below mu = 1 there is no 2-cycle: Newton on P^2 there returns to the fixed point or fails.
    let sw = Switch {
        dp: 0.01,
        dir: -1.0,
        deltas: &[0.1, 0.03],
        distinct: 1e-6,
    };
    let start = switch_at_flip(&quad, &twice, &flip.point, &sw, &opts((0.5, 1.7))).unwrap();
    assert!((start.p - 1.01).abs() < 1e-9, "{start:?}");
    assert!(((start.x[0] - 1.0).abs() - 0.1).abs() < 1e-8, "{start:?}");
    // Its tangent points away from the flip.
    assert!(start.tangent[2] > 0.0);
}
