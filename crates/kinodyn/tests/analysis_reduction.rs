//! Nonholonomic reduction: the unicycle of Example 4, a dynamic car (closed forms by
//! hand, power balance), multipliers checked against the full equation (2), the
//! pseudo-acceleration input, and the dynamic extension.

use kinodyn::lie::generic_rank::SamplePoints;
use kinodyn::model::Model;
use kinodyn::nonholonomic_reduction::{
    ConstrainedSystem, ReducedModel, control_form, dynamic_extension, input_condition,
    input_for_pseudo_acceleration, multipliers, pseudo_acceleration_symbols, reduce,
};
use kinodyn_sym::{Expr, Symbol, equivalent, eval, parse};
use rustc_hash::FxHashMap;

fn s(n: &str) -> Symbol {
    Symbol::new(n)
}
fn p(e: &str) -> Expr {
    parse(e).unwrap()
}
fn zeros(n: usize) -> Vec<Expr> {
    vec![Expr::zero(); n]
}
fn mat(rows: &[&[&str]]) -> Vec<Vec<Expr>> {
    rows.iter()
        .map(|r| r.iter().map(|e| p(e)).collect())
        .collect()
}

fn unicycle_dynamic(f_ext: Vec<Expr>) -> ConstrainedSystem {
    let m = Model::load("unicycle_dynamic").unwrap();
    ConstrainedSystem {
        q: m.coordinate_symbols(),
        qdot: m.velocity_symbols(),
        v: vec![s("v"), s("omega")],
        inputs: vec![s("u1"), s("u2")],
        mass_matrix: m.mass_matrix().unwrap().to_vec(),
        // K is constant and V = 0: n = K̇q̇ − ½∇(q̇ᵀKq̇) + ∇V = 0.
        b: zeros(3),
        f_ext,
        a: m.pfaffian().to_vec(),
        s: m.input_matrix().unwrap().to_vec(),
        g: m.kinematics_g().unwrap().to_vec(),
    }
}

#[test]
fn unicycle_reduces_to_diag_m_j() {
    let r = reduce(&unicycle_dynamic(zeros(3))).unwrap();
    let expect_m = mat(&[&["m", "0"], &["0", "J"]]);
    for i in 0..2 {
        for j in 0..2 {
            assert!(equivalent(&r.mass_matrix[i][j], &expect_m[i][j]));
            assert!(equivalent(
                &r.input_matrix[i][j],
                &Expr::int(i64::from(i == j))
            ));
        }
        assert!(r.b[i].is_zero());
    }
    let pts = SamplePoints::new(
        &r.q,
        &[(s("m"), 1.0), (s("J"), 0.1)].into_iter().collect(),
        4,
        1,
    );
    assert!(input_condition(&r, &pts).unwrap().invertible);
}

#[test]
fn unicycle_multiplier_is_minus_m_v_omega() {
    // m(sin θ ẍ − cos θ ÿ) = λ, with ẍ = cos θ v̇ − sin θ vω, ÿ = sin θ v̇ + cos θ vω.
    let lambda = multipliers(&unicycle_dynamic(zeros(3))).unwrap();
    assert_eq!(lambda.len(), 1);
    assert!(equivalent(&lambda[0], &p("-m*v*omega")), "{}", lambda[0]);
}

#[test]
fn viscous_drag_enters_the_bias() {
    // f_ext = −c q̇: b = Gᵀ(−f_ext)|_{q̇=Gv} = c GᵀG v = (c v, c ω).
    let f_ext = vec![p("-c*x_dot"), p("-c*y_dot"), p("-c*theta_dot")];
    let r = reduce(&unicycle_dynamic(f_ext)).unwrap();
    assert!(equivalent(&r.b[0], &p("c*v")));
    assert!(equivalent(&r.b[1], &p("c*omega")));
}

/// A rear-wheel-drive car with K = diag(m, m, J, Jp), S: u1 along the heading, u2
/// steering torque.
fn car() -> ConstrainedSystem {
    let m = Model::load("car_rwd").unwrap();
    ConstrainedSystem {
        q: m.coordinate_symbols(),
        qdot: m.velocity_symbols(),
        v: vec![s("v"), s("omega")],
        inputs: vec![s("u1"), s("u2")],
        mass_matrix: mat(&[
            &["m", "0", "0", "0"],
            &["0", "m", "0", "0"],
            &["0", "0", "J", "0"],
            &["0", "0", "0", "Jp"],
        ]),
        b: zeros(4),
        f_ext: zeros(4),
        a: m.pfaffian().to_vec(),
        s: mat(&[
            &["cos(theta)", "0"],
            &["sin(theta)", "0"],
            &["0", "0"],
            &["0", "1"],
        ]),
        g: m.kinematics_g().unwrap().to_vec(),
    }
}

fn car_point(seed: u64) -> FxHashMap<Symbol, f64> {
    let vars: Vec<Symbol> = ["x", "y", "theta", "phi", "v", "omega", "u1", "u2"]
        .map(s)
        .to_vec();
    let fixed = [("m", 1.5), ("J", 0.4), ("Jp", 0.05), ("l", 2.5)]
        .into_iter()
        .map(|(n, v)| (s(n), v))
        .collect();
    SamplePoints::new(&vars, &fixed, 1, seed)
        .points
        .pop()
        .unwrap()
}

#[test]
fn car_reduced_model_matches_the_hand_derivation() {
    let r = reduce(&car()).unwrap();
    // M = diag(m + J tan²φ/l², Jp); b = (J tan φ sec²φ v ω / l², 0); B = I.
    assert!(equivalent(&r.mass_matrix[0][0], &p("m + J*tan(phi)^2/l^2")));
    assert!(r.mass_matrix[0][1].is_zero() && r.mass_matrix[1][0].is_zero());
    assert!(equivalent(&r.mass_matrix[1][1], &p("Jp")));
    assert!(
        equivalent(&r.b[0], &p("J*tan(phi)*v*omega/(l^2*cos(phi)^2)")),
        "{}",
        r.b[0]
    );
    assert!(r.b[1].is_zero());
    assert!(r.input_matrix[0][0].is_one() && r.input_matrix[1][1].is_one());
}

fn num(e: &Expr, at: &FxHashMap<Symbol, f64>) -> f64 {
    eval(e, at).unwrap()
}

/// v̇ = M⁻¹(Bu − b) numerically (m = 2).
fn vdot(r: &ReducedModel, at: &FxHashMap<Symbol, f64>) -> [f64; 2] {
    let mm: Vec<Vec<f64>> = r
        .mass_matrix
        .iter()
        .map(|row| row.iter().map(|e| num(e, at)).collect())
        .collect();
    let u = [at[&s("u1")], at[&s("u2")]];
    let rhs: Vec<f64> = (0..2)
        .map(|i| {
            (0..2)
                .map(|j| num(&r.input_matrix[i][j], at) * u[j])
                .sum::<f64>()
                - num(&r.b[i], at)
        })
        .collect();
    let det = mm[0][0] * mm[1][1] - mm[0][1] * mm[1][0];
    [
        (mm[1][1] * rhs[0] - mm[0][1] * rhs[1]) / det,
        (-mm[1][0] * rhs[0] + mm[0][0] * rhs[1]) / det,
    ]
}

#[test]
fn multipliers_satisfy_the_full_equations_of_motion() {
    // With q̈ = Ġv + G v̇ from the reduced model and λ from the constraint-level
    // formula, K q̈ + n − f_ext − Aλ − S u = 0 componentwise: two routes agree.
    let sys = car();
    let r = reduce(&sys).unwrap();
    let lambda = multipliers(&sys).unwrap();
    assert_eq!(lambda.len(), 2);
    for seed in 1..=4 {
        let at = car_point(seed);
        let vd = vdot(&r, &at);
        let qdd: Vec<f64> = (0..4)
            .map(|i| {
                num(&r.gdot_v[i], &at) + (0..2).map(|j| num(&sys.g[i][j], &at) * vd[j]).sum::<f64>()
            })
            .collect();
        let u = [at[&s("u1")], at[&s("u2")]];
        let lam: Vec<f64> = lambda.iter().map(|l| num(l, &at)).collect();
        for i in 0..4 {
            let kq: f64 = (0..4)
                .map(|j| num(&sys.mass_matrix[i][j], &at) * qdd[j])
                .sum();
            let al: f64 = (0..2).map(|c| num(&sys.a[c][i], &at) * lam[c]).sum();
            let su: f64 = (0..2).map(|j| num(&sys.s[i][j], &at) * u[j]).sum();
            let res = kq - al - su;
            assert!(res.abs() < 1e-9, "row {i}: residual {res} at seed {seed}");
        }
    }
}

#[test]
fn reduced_bias_satisfies_the_power_balance() {
    // With n = 0 and no f_ext, constraint forces do no work: d/dt(½vᵀMv) = vᵀBu,
    // i.e. vᵀb = ½ vᵀṀv with Ṁ = Σ_l ∂M/∂q_l (Gv)_l (finite differences along Gv).
    let sys = car();
    let r = reduce(&sys).unwrap();
    for seed in 5..=8 {
        let at = car_point(seed);
        let v = [at[&s("v")], at[&s("omega")]];
        let qdot: Vec<f64> = (0..4)
            .map(|i| (0..2).map(|j| num(&sys.g[i][j], &at) * v[j]).sum())
            .collect();
        let h = 1e-6;
        let shifted = |sign: f64| {
            let mut b = at.clone();
            for (i, q) in sys.q.iter().enumerate() {
                *b.get_mut(q).unwrap() += sign * h * qdot[i];
            }
            let mm: f64 = (0..2)
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|(i, j)| v[i] * num(&r.mass_matrix[i][j], &b) * v[j])
                .sum();
            mm
        };
        let half_vmdotv = (shifted(1.0) - shifted(-1.0)) / (2.0 * h) / 2.0;
        let vb: f64 = (0..2).map(|i| v[i] * num(&r.b[i], &at)).sum();
        assert!(
            (vb - half_vmdotv).abs() < 1e-6 * (1.0 + vb.abs()),
            "{vb} vs {half_vmdotv}"
        );
    }
}

#[test]
fn pseudo_acceleration_input_produces_the_acceleration() {
    let sys = car();
    let r = reduce(&sys).unwrap();
    let a = pseudo_acceleration_symbols(&r.v);
    assert_eq!(a, [s("v_dot"), s("omega_dot")]);
    let u = input_for_pseudo_acceleration(&r, &a).unwrap();
    for seed in 9..=11 {
        let mut at = car_point(seed);
        at.insert(a[0], 0.7);
        at.insert(a[1], -1.1);
        at.insert(s("u1"), num(&u[0], &at));
        at.insert(s("u2"), num(&u[1], &at));
        let vd = vdot(&r, &at);
        assert!((vd[0] - 0.7).abs() < 1e-10 && (vd[1] + 1.1).abs() < 1e-10);
    }
}

#[test]
fn control_form_and_dynamic_extension() {
    let sys = car();
    let r = reduce(&sys).unwrap();
    let cf = control_form(&r).unwrap();
    assert_eq!(cf.state.len(), 6);
    let at = car_point(12);
    let vd = vdot(&r, &at);
    let rhs = cf.rhs();
    assert!((num(&rhs[4], &at) - vd[0]).abs() < 1e-10);
    assert!((num(&rhs[5], &at) - vd[1]).abs() < 1e-10);
    let ext = dynamic_extension(&r.g, &r.q, &r.v);
    assert_eq!(ext.inputs, [s("v_dot"), s("omega_dot")]);
    for i in 0..4 {
        assert!(equivalent(&ext.f[i], &cf.f[i]));
    }
    assert!(ext.f[4].is_zero() && ext.f[5].is_zero());
    assert!(ext.g[4][0].is_one() && ext.g[5][1].is_one() && ext.g[4][1].is_zero());
}

#[test]
fn sizes_are_checked() {
    let mut sys = unicycle_dynamic(zeros(3));
    sys.b = zeros(2);
    assert!(reduce(&sys).is_err());
}
