//! Growth vectors and controllability of textbook systems, singular points, and the
//! Lie bracket's identities (antisymmetry, Jacobi, finite differences).

use kinodyn::constraints::frobenius::constraint_counts;
use kinodyn::lie::accessibility::{PointRankStatus, accessibility, accessibility_with_known_rank};
use kinodyn::lie::generic_rank::SamplePoints;
use kinodyn::lie::lie_bracket;
use kinodyn_sym::{Expr, Symbol, eval, normal, parse};
use proptest::prelude::*;
use rustc_hash::FxHashMap;

fn syms(names: &[&str]) -> Vec<Symbol> {
    names.iter().map(|s| Symbol::new(s)).collect()
}
fn field(items: &[&str]) -> Vec<Expr> {
    items.iter().map(|s| parse(s).unwrap()).collect()
}
fn names(k: usize) -> Vec<String> {
    (1..=k).map(|j| format!("g{j}")).collect()
}
fn fixed(pairs: &[(&str, f64)]) -> FxHashMap<Symbol, f64> {
    pairs.iter().map(|(s, v)| (Symbol::new(s), *v)).collect()
}

/// The standard chained form with n states: ẋ1 = u1, ẋ2 = u2, ẋᵢ = xᵢ₋₁u1 (i ≥ 3).
fn chained_form(n: usize) -> (Vec<Symbol>, Vec<Vec<Expr>>) {
    let x: Vec<Symbol> = (1..=n).map(|i| Symbol::new(&format!("x{i}"))).collect();
    let mut g1 = vec![Expr::one(), Expr::zero()];
    g1.extend((3..=n).map(|i| Expr::symbol(x[i - 2])));
    let mut g2 = vec![Expr::zero(), Expr::one()];
    g2.extend((3..=n).map(|_| Expr::zero()));
    (x, vec![g1, g2])
}

#[test]
fn chained_forms_grow_one_dimension_per_level() {
    for n in 3..=6 {
        let (x, g) = chained_form(n);
        let pts = SamplePoints::new(&x, &FxHashMap::default(), 5, 3);
        let a = accessibility(&g, &names(2), &x, &pts, None).unwrap();
        let expected: Vec<usize> = (2..=n).collect();
        assert_eq!(a.growth_vector, expected, "chained form of size {n}");
        assert_eq!(a.degree_of_nonholonomy(), n - 1);
        assert!(a.full_rank());
        // The basis brackets are the ad^k_{g1} g2 = ±eₖ₊₂: constant fields.
        for (b, f) in a.basis.iter().zip(a.normalized_basis()).skip(2) {
            assert!(f.iter().all(|e| e.as_num().is_some()), "{}", b.word);
        }
        let (c, _) = constraint_counts(&g, &x, &pts).unwrap();
        assert_eq!(
            (c.constraints, c.holonomic, c.nonholonomic),
            (n - 2, 0, n - 2)
        );
    }
}

#[test]
fn rolling_disk_is_controllable() {
    // Vertical disk of radius r: ẋ = r cos θ φ̇, ẏ = r sin θ φ̇ (Murray, Li, Sastry,
    // A Mathematical Introduction to Robotic Manipulation, ch. 7).
    let q = syms(&["x", "y", "theta", "phi"]);
    let g = [
        field(&["r*cos(theta)", "r*sin(theta)", "0", "1"]),
        field(&["0", "0", "1", "0"]),
    ];
    let pts = SamplePoints::new(&q, &fixed(&[("r", 0.3)]), 5, 4);
    let (c, a) = constraint_counts(&g, &q, &pts).unwrap();
    assert_eq!(a.growth_vector, [2, 3, 4]);
    assert_eq!((c.holonomic, c.nonholonomic), (0, 2));
}

#[test]
fn car_with_one_trailer_has_growth_vector_2_3_4_5() {
    // Murray & Sastry, "Nonholonomic motion planning: steering using sinusoids"
    // (IEEE TAC 1993): the car with one trailer converts to the 5-state chained form.
    let q = syms(&["x", "y", "phi", "theta0", "theta1"]);
    let g = [
        field(&[
            "cos(theta0)",
            "sin(theta0)",
            "0",
            "tan(phi)/l",
            "sin(theta0 - theta1)/d1",
        ]),
        field(&["0", "0", "1", "0", "0"]),
    ];
    let pts = SamplePoints::new(&q, &fixed(&[("l", 2.5), ("d1", 3.0)]), 5, 5);
    let (c, a) = constraint_counts(&g, &q, &pts).unwrap();
    assert_eq!(a.growth_vector, [2, 3, 4, 5]);
    assert_eq!(a.degree_of_nonholonomy(), 4);
    assert_eq!((c.constraints, c.holonomic, c.nonholonomic), (3, 0, 3));
}

#[test]
fn partly_integrable_set_has_one_holonomic_constraint() {
    // q = (x, y, θ, z): the unicycle's sin θ dx − cos θ dy = 0 and dz − dθ = 0
    // (h = z − θ). G spans (cos θ, sin θ, 0, 0) and (0, 0, 1, 1): closure of dim 3.
    let q = syms(&["x", "y", "theta", "z"]);
    let g = [
        field(&["cos(theta)", "sin(theta)", "0", "0"]),
        field(&["0", "0", "1", "1"]),
    ];
    let pts = SamplePoints::new(&q, &FxHashMap::default(), 5, 6);
    let (c, a) = constraint_counts(&g, &q, &pts).unwrap();
    assert_eq!(a.growth_vector, [2, 3]);
    assert_eq!(c.closure_dimension, 3);
    assert_eq!((c.holonomic, c.nonholonomic), (1, 1));
}

#[test]
fn involutive_distribution_is_all_holonomic() {
    // q̇ = (−y, x, 0)v1 + (0, 0, 1)v2 preserves x² + y²: one holonomic constraint.
    let q = syms(&["x", "y", "z"]);
    let g = [field(&["-y", "x", "0"]), field(&["0", "0", "1"])];
    let pts = SamplePoints::new(&q, &FxHashMap::default(), 5, 7);
    let (c, a) = constraint_counts(&g, &q, &pts).unwrap();
    assert_eq!(a.growth_vector, [2]);
    assert_eq!(a.degree_of_nonholonomy(), 1);
    assert_eq!((c.holonomic, c.nonholonomic), (1, 0));
}

#[test]
fn singular_point_is_reported() {
    // ẋ3 = x1 x3 v2: the plane x3 = 0 is invariant; rank 2 there, 3 elsewhere.
    let q = syms(&["x1", "x2", "x3"]);
    let g = [field(&["1", "0", "0"]), field(&["0", "1", "x1*x3"])];
    let pts = SamplePoints::new(&q, &FxHashMap::default(), 5, 8);
    let at = SamplePoints::single(fixed(&[("x1", 0.5), ("x2", 0.0), ("x3", 0.0)]));
    let a = accessibility(&g, &names(2), &q, &pts, Some(&at)).unwrap();
    assert_eq!(a.growth_vector, [2, 3]);
    let p = a.at_point.unwrap();
    assert_eq!((p.rank, p.generic_rank, p.singular()), (2, 3, true));
    assert_eq!(p.status, PointRankStatus::Singular);
}

#[test]
fn rank_restored_by_longer_brackets_is_not_singular() {
    // ẋ3 = x1² v2: [g1, g2] = (0, 0, 2x1) vanishes at x1 = 0, [g1, [g1, g2]] = (0, 0, 2)
    // does not.
    let q = syms(&["x1", "x2", "x3"]);
    let g = [field(&["1", "0", "0"]), field(&["0", "1", "x1^2"])];
    let pts = SamplePoints::new(&q, &FxHashMap::default(), 5, 9);
    let at = SamplePoints::single(fixed(&[("x1", 0.0), ("x2", 0.3), ("x3", -0.2)]));
    let a = accessibility(&g, &names(2), &q, &pts, Some(&at)).unwrap();
    assert_eq!(a.growth_vector, [2, 3]);
    assert_eq!(a.at_point.unwrap().rank, 3);
    assert_eq!(a.at_point.unwrap().status, PointRankStatus::Regular);
}

#[test]
fn a_bracket_search_cut_short_is_not_computed_rather_than_singular() {
    // Three fields on R¹²: ẋ₁ = v₁ and a chain x_{i+1} = x_i-dependent terms, so that
    // at the origin the rank is restored only by brackets of length 11, far past the
    // 256 fields of the point search (3 generators: 3 + 6 + 18 + …).
    let n = 12;
    let names_q: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
    let q = syms(&names_q.iter().map(String::as_str).collect::<Vec<_>>());
    let unit = |k: usize| -> Vec<String> {
        (0..n)
            .map(|i| if i == k { "1".into() } else { "0".into() })
            .collect()
    };
    let g1 = unit(0);
    // g2 = Σ x₁^(i) ∂/∂x_{i+1}, i = 1..n−1: [g1, …[g1, g2]] of length k is nonzero at
    // x₁ = 0 only in component k + 1, reached at length n.
    let g2: Vec<String> = (0..n)
        .map(|i| {
            if i == 0 {
                "0".into()
            } else {
                format!("x1^{i}")
            }
        })
        .collect();
    let g3 = unit(1);
    let fields: Vec<Vec<Expr>> = [g1, g2, g3]
        .iter()
        .map(|f| field(&f.iter().map(String::as_str).collect::<Vec<_>>()))
        .collect();
    let pts = SamplePoints::new(&q, &FxHashMap::default(), 5, 10);
    let zero: Vec<(&str, f64)> = names_q.iter().map(|s| (s.as_str(), 0.0)).collect();
    let at = SamplePoints::single(fixed(&zero));
    let a = accessibility(&fields, &names(3), &q, &pts, Some(&at)).unwrap();
    let p = a.at_point.unwrap();
    assert!(p.rank < p.generic_rank, "{p:?}");
    assert_eq!(p.status, PointRankStatus::NotComputed, "{p:?}");
    assert!(!p.singular());
    // Given the rank from elsewhere (all of it), the point is regular.
    let b = accessibility_with_known_rank(&fields, &names(3), &q, &pts, Some(&at), p.generic_rank)
        .unwrap();
    assert_eq!(b.at_point.unwrap().status, PointRankStatus::Regular);
}

// ------------------------------------------------------------- bracket identities

const VARS: [&str; 3] = ["x", "y", "z"];

fn term() -> impl Strategy<Value = String> {
    (
        -3i64..=3,
        0u32..=2,
        0usize..3,
        prop_oneof![Just("sin"), Just("cos"), Just("")],
        -2i64..=2,
        0usize..3,
    )
        .prop_map(|(c, e, v, f, k, w)| {
            let poly = format!("{c}*{}^{e}", VARS[v]);
            if f.is_empty() {
                poly
            } else {
                format!("{poly}*{f}({k}*{} + {})", VARS[w], VARS[(w + 1) % 3])
            }
        })
}

fn component() -> impl Strategy<Value = Expr> {
    prop::collection::vec(term(), 1..=2).prop_map(|ts| parse(&ts.join(" + ")).unwrap())
}

fn vector_field() -> impl Strategy<Value = Vec<Expr>> {
    prop::collection::vec(component(), 3)
}

fn q3() -> Vec<Symbol> {
    syms(&VARS)
}

fn value(f: &[Expr], at: &[(&str, f64)]) -> Vec<f64> {
    f.iter().map(|e| eval(e, at).unwrap()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn bracket_is_antisymmetric(f in vector_field(), g in vector_field()) {
        let q = q3();
        let (a, b) = (lie_bracket(&f, &g, &q), lie_bracket(&g, &f, &q));
        for (x, y) in a.iter().zip(&b) {
            prop_assert!(normal(&(x + y)).is_zero());
        }
    }

    #[test]
    fn jacobi_identity_holds(f in vector_field(), g in vector_field(), h in vector_field()) {
        let q = q3();
        let a = lie_bracket(&f, &lie_bracket(&g, &h, &q), &q);
        let b = lie_bracket(&g, &lie_bracket(&h, &f, &q), &q);
        let c = lie_bracket(&h, &lie_bracket(&f, &g, &q), &q);
        for i in 0..3 {
            prop_assert!(normal(&Expr::add_all([a[i].clone(), b[i].clone(), c[i].clone()])).is_zero());
        }
    }

    #[test]
    fn bracket_matches_finite_differences(
        f in vector_field(), g in vector_field(),
        p in prop::array::uniform3(-1.0f64..1.0),
    ) {
        // [f, g] = (∂g/∂q) f − (∂f/∂q) g with central differences of the Jacobians.
        let q = q3();
        let at: Vec<(&str, f64)> = VARS.iter().copied().zip(p).collect();
        let b = value(&lie_bracket(&f, &g, &q), &at);
        let h = 1e-5;
        let jac = |v: &[Expr], j: usize| -> Vec<f64> {
            let mut plus = at.clone();
            let mut minus = at.clone();
            plus[j].1 += h;
            minus[j].1 -= h;
            value(v, &plus).iter().zip(value(v, &minus)).map(|(a, b)| (a - b) / (2.0 * h)).collect()
        };
        let (fv, gv) = (value(&f, &at), value(&g, &at));
        let mut fd = [0.0; 3];
        for j in 0..3 {
            let (dg, df) = (jac(&g, j), jac(&f, j));
            for i in 0..3 {
                fd[i] += dg[i] * fv[j] - df[i] * gv[j];
            }
        }
        let scale = 1.0 + fd.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..3 {
            prop_assert!((b[i] - fd[i]).abs() < 1e-5 * scale, "{} vs {}", b[i], fd[i]);
        }
    }
}
