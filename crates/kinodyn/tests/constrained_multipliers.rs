//! The symbolic multipliers λ(q, v, u) of the reduction, against an independent
//! numeric solve of the saddle-point (KKT) system with nalgebra:
//!
//! K q̈ − A λ = S u − n,  Aᵀq̈ = −Ȧᵀq̇,  q̇ = G v,
//!
//! with K, A, S and Ȧᵀq̇ written out by hand from the model's equations (not read from
//! the library). The vertical rolling disk
//! (`tests/data/constrained/rolling_disk.toml`) is the regression: its λ divided by
//! sin 2θ, wrong at θ = π/2 and infinite at θ = 0, where the true λ is smooth.

use kinodyn::constrained_dynamics::ConstrainedDynamics;
use kinodyn::model::Model;
use kinodyn_sym::eval;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::FRAC_PI_2;

fn load(name: &str) -> Model {
    let path = format!(
        "{}/tests/data/constrained/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Model::load(&path).unwrap()
}

/// splitmix64: reproducible points without a dependency.
struct Points(u64);

impl Points {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// λ of K q̈ − Aλ = F, Aᵀq̈ = −c by a dense LU of the (n + k) saddle matrix.
fn kkt_lambda(k: &DMatrix<f64>, a: &DMatrix<f64>, f: &DVector<f64>, c: &DVector<f64>) -> Vec<f64> {
    let (n, kc) = (k.nrows(), a.ncols());
    let mut s = DMatrix::zeros(n + kc, n + kc);
    s.view_mut((0, 0), (n, n)).copy_from(k);
    s.view_mut((0, n), (n, kc)).copy_from(&(-a));
    s.view_mut((n, 0), (kc, n)).copy_from(&a.transpose());
    let mut rhs = DVector::zeros(n + kc);
    rhs.rows_mut(0, n).copy_from(f);
    rhs.rows_mut(n, kc).copy_from(&(-c));
    let x = s.lu().solve(&rhs).expect("a regular saddle matrix");
    x.rows(n, kc).iter().copied().collect()
}

#[test]
fn rolling_disk_multipliers_match_a_numeric_kkt_solve_including_theta_zero() {
    let model = load("rolling_disk");
    let c = ConstrainedDynamics::from_model(&model).unwrap();
    let lambda = c.multipliers().unwrap();
    let (m, jh, jr, r) = (1.0, 0.1, 0.2, 0.5); // the file's parameters
    let v_names = c.v_names();
    let mut pts = Points(0x5eed);
    for trial in 0..20 {
        let theta = match trial {
            0 => 0.0,
            1 => FRAC_PI_2,
            2 => std::f64::consts::PI,
            _ => 3.2 * pts.next(),
        };
        let (x, y, phi) = (pts.next(), pts.next(), 3.0 * pts.next());
        let v = [2.0 * pts.next(), 2.0 * pts.next()];
        let u = [pts.next(), pts.next()];
        let mut at: Vec<(&str, f64)> = vec![("m", m), ("J_h", jh), ("J_r", jr), ("R", r)];
        at.extend([("x", x), ("y", y), ("theta", theta), ("phi", phi)]);
        at.extend([(v_names[0].as_str(), v[0]), (v_names[1].as_str(), v[1])]);
        at.extend([("u_steer", u[0]), ("u_drive", u[1])]);
        // q̇ = G v with the library's G, itself checked against the rows.
        let qd: Vec<f64> = c
            .reduced
            .g
            .iter()
            .map(|row| {
                row.iter()
                    .zip(&v)
                    .map(|(e, vj)| eval(e, at.as_slice()).unwrap() * vj)
                    .sum()
            })
            .collect();
        let (ct, st) = (theta.cos(), theta.sin());
        assert!((qd[0] - r * ct * qd[3]).abs() < 1e-12 && (qd[1] - r * st * qd[3]).abs() < 1e-12);
        let k = DMatrix::from_diagonal(&DVector::from_vec(vec![m, m, jh, jr]));
        let a = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0, -r * ct, -r * st]);
        // S u − n with n = 0 (K constant, no potential); S acts on θ and φ.
        let f = DVector::from_vec(vec![0.0, 0.0, u[0], u[1]]);
        // (Ȧᵀq̇)ᵢ = q̇ᵀ(∂aᵢ/∂q)q̇: rows 1, 2 differ in θ only, in the φ entry.
        let c_vec = DVector::from_vec(vec![r * st * qd[2] * qd[3], -r * ct * qd[2] * qd[3]]);
        let want = kkt_lambda(&k, &a, &f, &c_vec);
        for (i, li) in lambda.iter().enumerate() {
            let got = eval(li, at.as_slice()).unwrap();
            assert!(
                (got - want[i]).abs() < 1e-9,
                "theta = {theta}: lambda[{i}] = {got}, the KKT solve gives {}",
                want[i]
            );
        }
    }
}

#[test]
fn rolling_disk_multipliers_have_no_trigonometric_denominator() {
    // det K · det(AᵀK⁻¹A) = J_h J_r + m R² J_h is constant: so is λ's denominator.
    let c = ConstrainedDynamics::from_model(&load("rolling_disk")).unwrap();
    for l in c.multipliers().unwrap() {
        let f = kinodyn_sym::normal::convert::from_expr(&l);
        assert!(
            !f.den.terms.iter().any(|t| !t.trig.is_one()),
            "lambda has a trigonometric denominator: {l}"
        );
    }
}

#[test]
fn four_bar_multipliers_are_derived_in_bounded_time_and_match_a_numeric_kkt_solve() {
    // The closed chain whose multipliers once grew past 11 GB in exact inverses.
    let model = load("four_bar");
    let start = std::time::Instant::now();
    let c = ConstrainedDynamics::from_model(&model).unwrap();
    let lambda = c.multipliers().unwrap();
    assert!(
        start.elapsed().as_secs_f64() < 20.0,
        "{:?}",
        start.elapsed()
    );
    let (l1, l2, l3, m1, m2, m3, g) = (0.4, 1.2, 0.8, 1.0, 2.0, 1.5, 9.81);
    let params = [
        ("l0", 1.0),
        ("l1", l1),
        ("l2", l2),
        ("l3", l3),
        ("m1", m1),
        ("m2", m2),
        ("m3", m3),
        ("g", g),
    ];
    let v_name = c.v_names()[0].clone();
    let mut pts = Points(0xf0ba);
    for _ in 0..20 {
        let th = [3.0 * pts.next(), 3.0 * pts.next(), 3.0 * pts.next()];
        let (v, u) = (2.0 * pts.next(), pts.next());
        let mut at: Vec<(&str, f64)> = params.to_vec();
        at.extend([("theta1", th[0]), ("theta2", th[1]), ("theta3", th[2])]);
        at.extend([(v_name.as_str(), v), ("tau", u)]);
        let qd: Vec<f64> = c
            .reduced
            .g
            .iter()
            .map(|row| eval(&row[0], at.as_slice()).unwrap() * v)
            .collect();
        let (s, co) = (th.map(f64::sin), th.map(f64::cos));
        // A = [∇h1, ∇h2] (3 × 2), and the library's G is feasible.
        let a = DMatrix::from_row_slice(
            3,
            2,
            &[
                -l1 * s[0],
                l1 * co[0],
                -l2 * s[1],
                l2 * co[1],
                l3 * s[2],
                -l3 * co[2],
            ],
        );
        let res = a.transpose() * DVector::from_column_slice(&qd);
        assert!(res.amax() < 1e-10 * (1.0 + v.abs()), "A^T G v = {res}");
        let cc = m2 * l1 * l2 / 2.0;
        let s12 = (th[0] - th[1]).sin();
        let k = DMatrix::from_row_slice(
            3,
            3,
            &[
                m1 * l1 * l1 / 3.0 + m2 * l1 * l1,
                cc * (th[0] - th[1]).cos(),
                0.0,
                cc * (th[0] - th[1]).cos(),
                m2 * l2 * l2 / 3.0,
                0.0,
                0.0,
                0.0,
                m3 * l3 * l3 / 3.0,
            ],
        );
        // n = K̇q̇ − ½∇(q̇ᵀKq̇) + ∇V.
        let n = [
            cc * s12 * qd[1] * qd[1] + g * (m1 * l1 / 2.0 + m2 * l1) * co[0],
            -cc * s12 * qd[0] * qd[0] + g * m2 * l2 / 2.0 * co[1],
            g * m3 * l3 / 2.0 * co[2],
        ];
        let f = DVector::from_vec(vec![u - n[0], -n[1], -n[2]]);
        let sq = [qd[0] * qd[0], qd[1] * qd[1], qd[2] * qd[2]];
        let c_vec = DVector::from_vec(vec![
            -l1 * co[0] * sq[0] - l2 * co[1] * sq[1] + l3 * co[2] * sq[2],
            -l1 * s[0] * sq[0] - l2 * s[1] * sq[1] + l3 * s[2] * sq[2],
        ]);
        let want = kkt_lambda(&k, &a, &f, &c_vec);
        for (i, li) in lambda.iter().enumerate() {
            let got = eval(li, at.as_slice()).unwrap();
            assert!(
                (got - want[i]).abs() < 1e-9 * (1.0 + want[i].abs()),
                "q = {th:?}: lambda[{i}] = {got}, the KKT solve gives {}",
                want[i]
            );
        }
    }
}
