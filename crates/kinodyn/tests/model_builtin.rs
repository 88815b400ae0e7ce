//! The built-in models load, and say what the lecture says: each is checked against a
//! closed form evaluated independently in f64 at random points.

use kinodyn::model::{CoordinateKind, Model, ModelKind, builtin};
use kinodyn_sym::{Expr, Symbol, diff, eval, jacobian};
use std::collections::HashMap;

/// Deterministic pseudo-random numbers in [-2, 2).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    }
}

/// Parameter values, and random values of every coordinate and velocity.
fn point(m: &Model, rng: &mut Rng) -> HashMap<Symbol, f64> {
    let mut b = m.parameter_values();
    for c in m.coordinates() {
        b.insert(c.symbol, rng.next());
        b.insert(c.velocity, rng.next());
    }
    b
}

fn val(e: &Expr, b: &HashMap<Symbol, f64>) -> f64 {
    eval(e, b).unwrap()
}

fn vals(rows: &[Vec<Expr>], b: &HashMap<Symbol, f64>) -> Vec<Vec<f64>> {
    rows.iter()
        .map(|r| r.iter().map(|e| val(e, b)).collect())
        .collect()
}

fn get(b: &HashMap<Symbol, f64>, name: &str) -> f64 {
    b[&Symbol::new(name)]
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

fn assert_matrix(got: &[Vec<f64>], want: &[Vec<f64>], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: rows");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(g.len(), w.len(), "{what}: row {i}");
        for (j, (a, b)) in g.iter().zip(w).enumerate() {
            assert!(close(*a, *b), "{what}[{i}][{j}]: {a} vs {b}");
        }
    }
}

#[test]
fn every_builtin_loads_and_is_listed_with_its_title() {
    let list = builtin::list();
    assert_eq!(list.len(), builtin::ALL.len());
    for (name, title) in &list {
        let m = Model::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(m.name(), *name, "the file's name matches its table entry");
        assert_eq!(m.title(), title);
        assert!(
            !title.is_empty() && m.source().is_some(),
            "{name} has a title and a source"
        );
        assert_eq!(m.text(), builtin::get(name).unwrap().text);
        if *name != "planar_2link" {
            // planar_2link keeps the plain `l1 = 1.0` form of parameters, with comments.
            for p in m.parameters() {
                assert!(
                    p.unit.is_some() && p.doc.is_some(),
                    "{name}.{} has a unit and a doc",
                    p.name
                );
            }
        }
    }
    for name in [
        "unicycle",
        "unicycle_dynamic",
        "planar_2link",
        "boat",
        "car_rwd",
        "car_fwd",
        "pendulum",
        "cart_pole",
        "acrobot",
        "differential_drive",
    ] {
        assert!(list.iter().any(|(n, _)| *n == name), "{name} is built in");
    }
}

#[test]
fn kinds_sizes_and_names_follow_design() {
    let cases: &[(&str, ModelKind, &[&str], &[&str])] = &[
        ("unicycle", ModelKind::Kinematic, &["x", "y", "theta"], &[]),
        (
            "unicycle_dynamic",
            ModelKind::NonholonomicDynamic,
            &["x", "y", "theta"],
            &["u1", "u2"],
        ),
        (
            "planar_2link",
            ModelKind::Dynamic,
            &["q1", "q2"],
            &["tau1", "tau2"],
        ),
        (
            "boat",
            ModelKind::Dynamic,
            &["x", "y", "theta"],
            &["u1", "u2"],
        ),
        (
            "car_rwd",
            ModelKind::Kinematic,
            &["x", "y", "theta", "phi"],
            &[],
        ),
        (
            "car_fwd",
            ModelKind::Kinematic,
            &["x", "y", "theta", "phi"],
            &[],
        ),
        ("cart_pole", ModelKind::Dynamic, &["x", "theta"], &["F"]),
        ("acrobot", ModelKind::Dynamic, &["q1", "q2"], &["tau2"]),
        ("pendulum", ModelKind::Dynamic, &["q"], &["tau"]),
        (
            "differential_drive",
            ModelKind::Kinematic,
            &["x", "y", "theta"],
            &[],
        ),
    ];
    for (name, kind, coords, inputs) in cases {
        let m = Model::load(name).unwrap();
        assert_eq!(m.kind(), *kind, "{name}");
        assert_eq!(
            m.coordinate_names(),
            *coords,
            "{name}: coordinates in file order"
        );
        assert_eq!(m.inputs(), *inputs, "{name}");
        let dots: Vec<String> = coords.iter().map(|c| format!("{c}_dot")).collect();
        assert_eq!(
            m.velocity_symbols(),
            dots.iter().map(|d| Symbol::new(d)).collect::<Vec<_>>()
        );
    }
    let car = Model::load("car_rwd").unwrap();
    let kinds: Vec<_> = car.coordinates().iter().map(|c| c.kind).collect();
    assert_eq!(
        kinds,
        [
            CoordinateKind::Length,
            CoordinateKind::Length,
            CoordinateKind::Angle,
            CoordinateKind::Angle
        ]
    );
    assert_eq!(car.kinematics_inputs().unwrap(), ["v", "omega"]);
    let names: Vec<&str> = car.parameters().iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["l", "phi_max"]);
}

#[test]
fn pfaffian_rows_annihilate_g() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for b in builtin::ALL {
        let m = Model::load(b.name).unwrap();
        let (Some(g), false) = (m.kinematics_g(), m.pfaffian().is_empty()) else {
            continue;
        };
        for _ in 0..20 {
            let at = point(&m, &mut rng);
            let (a, g) = (vals(m.pfaffian(), &at), vals(g, &at));
            for row in &a {
                for j in 0..g[0].len() {
                    let s: f64 = row.iter().zip(&g).map(|(ai, gi)| ai * gi[j]).sum();
                    assert!(s.abs() < 1e-12, "{}: a·g_{j} = {s}", b.name);
                }
            }
        }
    }
}

#[test]
fn g_of_unicycle_and_cars_is_the_lectures() {
    let mut rng = Rng(7);
    for name in ["unicycle", "unicycle_dynamic", "car_rwd", "car_fwd"] {
        let m = Model::load(name).unwrap();
        for _ in 0..10 {
            let at = point(&m, &mut rng);
            let th = get(&at, "theta");
            let want = match name {
                "car_rwd" => {
                    let (phi, l) = (get(&at, "phi"), get(&at, "l"));
                    vec![
                        vec![th.cos(), 0.0],
                        vec![th.sin(), 0.0],
                        vec![phi.tan() / l, 0.0],
                        vec![0.0, 1.0],
                    ]
                }
                "car_fwd" => {
                    let (phi, l) = (get(&at, "phi"), get(&at, "l"));
                    vec![
                        vec![th.cos() * phi.cos(), 0.0],
                        vec![th.sin() * phi.cos(), 0.0],
                        vec![phi.sin() / l, 0.0],
                        vec![0.0, 1.0],
                    ]
                }
                _ => vec![vec![th.cos(), 0.0], vec![th.sin(), 0.0], vec![0.0, 1.0]],
            };
            assert_matrix(&vals(m.kinematics_g().unwrap(), &at), &want, name);
            let a = vals(m.pfaffian(), &at);
            assert!(
                close(a[0][0], th.sin()) && close(a[0][1], -th.cos()) && a[0][2] == 0.0,
                "{name}: a = (sin θ, −cos θ, 0, …)"
            );
        }
    }
}

#[test]
fn differential_drive_is_a_unicycle_in_wheel_speeds() {
    let m = Model::load("differential_drive").unwrap();
    let mut rng = Rng(11);
    for _ in 0..10 {
        let at = point(&m, &mut rng);
        let (wr, wl) = (rng.next(), rng.next());
        let (r, b, th) = (get(&at, "r"), get(&at, "b"), get(&at, "theta"));
        let (v, w) = (r * (wr + wl) / 2.0, r * (wr - wl) / b);
        let g = vals(m.kinematics_g().unwrap(), &at);
        let qdot: Vec<f64> = g.iter().map(|row| row[0] * wr + row[1] * wl).collect();
        assert!(close(qdot[0], v * th.cos()) && close(qdot[1], v * th.sin()) && close(qdot[2], w));
    }
}

/// GᵀKG = diag(m, J) and GᵀS = I₂ for the dynamic unicycle (lecture, Example 4).
#[test]
fn unicycle_dynamic_reduces_to_the_lectures_m_and_b() {
    let m = Model::load("unicycle_dynamic").unwrap();
    let mut rng = Rng(3);
    for _ in 0..10 {
        let at = point(&m, &mut rng);
        let (k, s, g) = (
            vals(m.mass_matrix().unwrap(), &at),
            vals(m.input_matrix().unwrap(), &at),
            vals(m.kinematics_g().unwrap(), &at),
        );
        let gt_x = |x: &[Vec<f64>]| -> Vec<Vec<f64>> {
            (0..2)
                .map(|i| {
                    (0..x[0].len())
                        .map(|j| (0..3).map(|r| g[r][i] * x[r][j]).sum())
                        .collect()
                })
                .collect()
        };
        let kg: Vec<Vec<f64>> = (0..3)
            .map(|i| {
                (0..2)
                    .map(|j| (0..3).map(|r| k[i][r] * g[r][j]).sum())
                    .collect()
            })
            .collect();
        let (mass, j) = (get(&at, "m"), get(&at, "J"));
        assert_matrix(&gt_x(&kg), &[vec![mass, 0.0], vec![0.0, j]], "GᵀKG");
        assert_matrix(&gt_x(&s), &[vec![1.0, 0.0], vec![0.0, 1.0]], "GᵀS");
    }
}

#[test]
fn planar_2link_is_design_md_and_its_variant_replaces_one_key() {
    let m = Model::load("planar_2link").unwrap();
    let v = m.with_variant("joint1_only").unwrap();
    assert_eq!(v.variant(), Some("joint1_only"));
    assert_eq!(m.variants()[0].0, "joint1_only");
    let at = point(&m, &mut Rng(5));
    assert_matrix(
        &vals(m.input_matrix().unwrap(), &at),
        &[vec![1.0, 0.0], vec![0.0, 1.0]],
        "B",
    );
    assert_matrix(
        &vals(v.input_matrix().unwrap(), &at),
        &[vec![1.0, 0.0], vec![0.0, 0.0]],
        "B joint 1 only",
    );
    assert_eq!(
        m.mass_matrix(),
        v.mass_matrix(),
        "the variant keeps the mass matrix"
    );
    assert_eq!(m.potential(), v.potential());
    // M of the lecture, Example 2 (l_2c read as l_c2), in f64.
    let p = |n: &str| get(&at, n);
    let c2 = p("q2").cos();
    let m12 = p("m2") * (p("lc2").powi(2) + p("l1") * p("lc2") * c2) + p("I2");
    let m11 = p("m1") * p("lc1").powi(2)
        + p("m2") * (p("l1").powi(2) + p("lc2").powi(2) + 2.0 * p("l1") * p("lc2") * c2)
        + p("I1")
        + p("I2");
    let want = [
        vec![m11, m12],
        vec![m12, p("m2") * p("lc2").powi(2) + p("I2")],
    ];
    assert_matrix(&vals(m.mass_matrix().unwrap(), &at), &want, "M");
    let defaults: Vec<(&str, f64)> = m
        .parameters()
        .iter()
        .map(|p| (p.name.as_str(), p.default))
        .collect();
    assert_eq!(
        defaults,
        [
            ("l1", 1.0),
            ("l2", 1.0),
            ("lc1", 0.5),
            ("lc2", 0.5),
            ("m1", 1.0),
            ("m2", 1.0),
            ("I1", 1.0 / 12.0),
            ("I2", 1.0 / 12.0),
            ("g", 9.81)
        ]
    );
}

/// T = Σ ½ m |ṗ|² + ½ I θ̇² and V = −Σ m g·p of a bodies model, by differentiation.
fn bodies_energy(m: &Model, at: &HashMap<Symbol, f64>) -> (f64, f64) {
    let q = m.coordinate_symbols();
    let qd: Vec<f64> = m.velocity_symbols().iter().map(|s| at[s]).collect();
    let rate = |exprs: &[Expr]| -> Vec<f64> {
        jacobian(exprs, &q)
            .iter()
            .map(|row| row.iter().zip(&qd).map(|(e, v)| val(e, at) * v).sum())
            .collect()
    };
    let gravity: Vec<f64> = m.gravity().unwrap().iter().map(|e| val(e, at)).collect();
    let (mut t, mut v) = (0.0, 0.0);
    for b in m.bodies() {
        let mass = val(&b.mass, at);
        t += 0.5 * mass * rate(&b.position).iter().map(|x| x * x).sum::<f64>();
        if let (Some(i), Some(a)) = (&b.inertia, &b.angle) {
            t += 0.5 * val(i, at) * rate(std::slice::from_ref(a))[0].powi(2);
        }
        v -= mass
            * b.position
                .iter()
                .zip(&gravity)
                .map(|(p, g)| val(p, at) * g)
                .sum::<f64>();
    }
    (t, v)
}

#[test]
fn acrobot_bodies_give_the_mass_matrix_and_potential_of_planar_2link() {
    let arm = Model::load("planar_2link").unwrap();
    let acro = Model::load("acrobot").unwrap();
    assert!(acro.mass_matrix().is_none() && acro.bodies().len() == 2);
    let mut rng = Rng(13);
    for _ in 0..10 {
        let at = point(&arm, &mut rng);
        let (t, v) = bodies_energy(&acro, &at);
        let mm = vals(arm.mass_matrix().unwrap(), &at);
        let qd = [get(&at, "q1_dot"), get(&at, "q2_dot")];
        let t_arm: f64 = (0..2)
            .map(|i| (0..2).map(|j| 0.5 * qd[i] * mm[i][j] * qd[j]).sum::<f64>())
            .sum();
        assert!(close(t, t_arm), "T: {t} vs {t_arm}");
        assert!(close(v, val(arm.potential().unwrap(), &at)), "V");
    }
    let at = point(&acro, &mut rng);
    assert_matrix(
        &vals(acro.input_matrix().unwrap(), &at),
        &[vec![0.0], vec![1.0]],
        "B",
    );
}

#[test]
fn cart_pole_bodies_give_its_closed_form_energy() {
    let m = Model::load("cart_pole").unwrap();
    let mut rng = Rng(17);
    for _ in 0..10 {
        let at = point(&m, &mut rng);
        let p = |n: &str| get(&at, n);
        let (xd, th, thd) = (p("x_dot"), p("theta"), p("theta_dot"));
        let t = 0.5 * (p("mc") + p("mp")) * xd * xd
            + p("mp") * p("lc") * th.cos() * xd * thd
            + 0.5 * (p("mp") * p("lc").powi(2) + p("Ip")) * thd * thd;
        let v = -p("mp") * p("g") * p("lc") * th.cos();
        let (tb, vb) = bodies_energy(&m, &at);
        assert!(close(t, tb) && close(v, vb), "T {t} {tb}, V {v} {vb}");
    }
}

/// −∂R/∂q̇ against −R(θ) D Rᵀ(θ) q̇, with D = diag(d1, d2, d3), or diag(dᵢ|·|) for quadratic drag.
#[test]
fn boat_drag_and_thrusters_are_the_lectures() {
    let base = Model::load("boat").unwrap();
    let mut rng = Rng(19);
    for quadratic in [false, true] {
        let m = if quadratic {
            base.with_variant("quadratic_drag").unwrap()
        } else {
            base.clone()
        };
        let r = m.dissipation().unwrap();
        for _ in 0..10 {
            let at = point(&m, &mut rng);
            let p = |n: &str| get(&at, n);
            let (th, xd, yd, thd) = (p("theta"), p("x_dot"), p("y_dot"), p("theta_dot"));
            let (c, s) = (th.cos(), th.sin());
            let body = [c * xd + s * yd, -s * xd + c * yd, thd];
            let d = [p("d1"), p("d2"), p("d3")];
            let f: Vec<f64> = (0..3)
                .map(|i| d[i] * body[i] * if quadratic { body[i].abs() } else { 1.0 })
                .collect();
            let want = [c * f[0] - s * f[1], s * f[0] + c * f[1], f[2]];
            for (i, v) in m.velocity_symbols().iter().enumerate() {
                let got = val(&diff(r, *v), &at);
                assert!(close(got, want[i]), "∂R/∂q̇_{i}: {got} vs {}", want[i]);
            }
            let rr = p("r");
            let b_body = [[1.0, 1.0], [0.0, 0.0], [-rr, rr]];
            let want_b: Vec<Vec<f64>> = vec![
                (0..2)
                    .map(|j| c * b_body[0][j] - s * b_body[1][j])
                    .collect(),
                (0..2)
                    .map(|j| s * b_body[0][j] + c * b_body[1][j])
                    .collect(),
                (0..2).map(|j| b_body[2][j]).collect(),
            ];
            assert_matrix(
                &vals(m.input_matrix().unwrap(), &at),
                &want_b,
                "B = R(θ)[[1,1],[0,0],[−r,r]]",
            );
            assert_matrix(
                &vals(m.mass_matrix().unwrap(), &at),
                &[
                    vec![p("m"), 0.0, 0.0],
                    vec![0.0, p("m"), 0.0],
                    vec![0.0, 0.0, p("J")],
                ],
                "K",
            );
        }
    }
}

#[test]
fn pendulum_damped_variant_adds_a_parameter_and_dissipation() {
    let m = Model::load("pendulum").unwrap();
    assert!(m.dissipation().is_none());
    let d = m.with_variant("damped").unwrap();
    assert_eq!(d.parameters().last().unwrap().name, "c");
    let at = point(&d, &mut Rng(23));
    let f = val(&diff(d.dissipation().unwrap(), Symbol::new("q_dot")), &at);
    assert!(close(f, get(&at, "c") * get(&at, "q_dot")));
}

#[test]
fn parameter_overrides_change_values_not_defaults_and_survive_variants() {
    let m = Model::load("planar_2link")
        .unwrap()
        .with_params(&[("m2", 3.5), ("g", 1.62)])
        .unwrap();
    let m2 = m.parameters().iter().find(|p| p.name == "m2").unwrap();
    assert_eq!((m2.default, m2.value), (1.0, 3.5));
    assert_eq!(m.parameter_values()[&Symbol::new("g")], 1.62);
    let v = m.with_variant("joint1_only").unwrap();
    assert_eq!(v.parameter_values()[&Symbol::new("m2")], 3.5);
}

#[test]
fn load_reads_a_file_by_path() {
    let dir = std::env::temp_dir().join(format!("kinodyn-model-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("spring.toml");
    std::fs::write(&path, "[coordinates]\nz = {}\na = {}\n[parameters]\nk = 2\n[dynamics]\nmass_matrix = [[1, 0], [0, 1]]\npotential = \"k*(z - a)^2/2\"\n").unwrap();
    let m = Model::load(path.to_str().unwrap()).unwrap();
    assert_eq!(m.name(), "spring", "name defaults to the file's stem");
    assert_eq!(
        m.coordinate_names(),
        ["z", "a"],
        "file order, not alphabetical"
    );
    assert_eq!(m.kind(), ModelKind::Dynamic);
    assert_eq!(
        m.input_matrix().unwrap(),
        [Vec::<Expr>::new(), Vec::new()],
        "no inputs: B is n × 0"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_model_is_shared_across_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Model>();
    let m = Model::load("unicycle").unwrap();
    let names = std::thread::scope(|s| s.spawn(|| m.coordinate_names().join(",")).join().unwrap());
    assert_eq!(names, "x,y,theta");
}
