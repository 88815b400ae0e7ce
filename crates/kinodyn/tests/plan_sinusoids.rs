//! Steering by sinusoids: chained form itself, the unicycle and the rear-wheel car
//! through their changes of coordinates, each plan integrated (RK4) through the
//! vehicle's own kinematics. Tolerance: the reached state within 1e-6 of the goal
//! (RK4 with steps ≤ 2·10⁻³ s over periods of 2π s errs by about 1e-10).
//! Also the singular chart of the car, and the input expressions' errors.

mod plan_support;

use kinodyn::plan::chained::{
    car_inputs, car_to_chained, chained_to_car, chained_to_unicycle, unicycle_inputs,
    unicycle_to_chained,
};
use kinodyn::plan::{
    Kinematics, Plan, PlanError, Segment, SinusoidOptions, integrate, pose_error, sinusoids_car,
    sinusoids_chained, sinusoids_unicycle,
};
use kinodyn::sym::{eval, parse};
use plan_support::Rng;

const STEP: f64 = 2e-3;

#[test]
fn chained_form_reaches_the_goal() {
    let mut rng = Rng::new(4);
    for n in [3usize, 4] {
        for _ in 0..25 {
            let z0: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let zf: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let opts = SinusoidOptions {
                period: rng.uniform(1.0, 4.0),
                amplitude: rng.uniform(0.5, 2.0),
            };
            let plan = sinusoids_chained(&z0, &zf, opts).unwrap();
            assert_eq!(plan.segments.len(), n - 1);
            let z = integrate(&plan, &Kinematics::Chained { n }, &z0, STEP).unwrap();
            for i in 0..n {
                assert!(
                    (z[i] - zf[i]).abs() < 1e-6,
                    "z{} = {} vs {}",
                    i + 1,
                    z[i],
                    zf[i]
                );
            }
        }
    }
}

#[test]
fn unicycle_reaches_the_goal() {
    let mut rng = Rng::new(5);
    for _ in 0..30 {
        let (start, goal) = (rng.pose(3.0), rng.pose(3.0));
        let plan = sinusoids_unicycle(&start, &goal, SinusoidOptions::default()).unwrap();
        let q = integrate(&plan, &Kinematics::Unicycle, &start, STEP).unwrap();
        let err = pose_error(&[q[0], q[1], q[2]], &goal);
        assert!(err < 1e-6, "error {err} from {start:?} to {goal:?}");
    }
}

#[test]
fn car_reaches_the_goal_and_ends_straight() {
    let mut rng = Rng::new(6);
    let wheelbase = 2.5;
    for _ in 0..15 {
        let start = [
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.0, 1.0),
        ];
        let goal = [
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.0, 1.0),
        ];
        let plan = sinusoids_car(&start, &goal, wheelbase, SinusoidOptions::default()).unwrap();
        let kin = Kinematics::CarRearDrive { wheelbase };
        let q = integrate(&plan, &kin, &[start[0], start[1], start[2], 0.0], STEP).unwrap();
        let err = pose_error(&[q[0], q[1], q[2]], &goal);
        assert!(err < 1e-6, "error {err} from {start:?} to {goal:?}");
        assert!(q[3].abs() < 1e-6, "ends with φ = {}", q[3]);
    }
}

#[test]
fn car_chart_is_singular_at_right_angles() {
    let opts = SinusoidOptions::default();
    let half_pi = std::f64::consts::FRAC_PI_2;
    assert!(matches!(
        sinusoids_car(&[0.0, 0.0, half_pi], &[1.0, 1.0, 0.0], 2.5, opts),
        Err(PlanError::ChainedFormSingular { which: "start", .. })
    ));
    assert!(matches!(
        sinusoids_car(&[0.0, 0.0, 0.0], &[1.0, 1.0, -half_pi], 2.5, opts),
        Err(PlanError::ChainedFormSingular { which: "goal", .. })
    ));
    // Facing backwards is outside the chart |θ| < π/2 as well.
    let e = sinusoids_car(&[0.0, 0.0, 3.0], &[1.0, 1.0, 0.0], 2.5, opts).unwrap_err();
    assert!(e.to_string().contains("singular at θ = ±π/2"), "{e}");
}

/// The changes of coordinates: inverse maps, and ż = chained(z, u) along the
/// vehicle's motion, with ż by central differences of z(q(t)).
#[test]
fn changes_of_coordinates_give_chained_form() {
    let mut rng = Rng::new(7);
    let h = 1e-6;
    let num = |x: f64| format!("({x})");
    let value = |e: &str| eval(&parse(e).unwrap(), &[("t", 0.0)]).unwrap();
    for _ in 0..50 {
        // Unicycle: u₁ = ω, u₂ = v − z₃ω.
        let q = rng.pose(3.0);
        let z = unicycle_to_chained(&q);
        let back = chained_to_unicycle(&z);
        assert!(pose_error(&back, &q) < 1e-12);
        let (v, w) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let flow = |t: f64| {
            let s = Kinematics::Unicycle
                .constant_input_flow(&q, &[v, w], t)
                .unwrap();
            unicycle_to_chained(&[s[0], s[1], s[2]])
        };
        let (a, b) = (flow(-h), flow(h));
        let zd: Vec<f64> = (0..3).map(|i| (b[i] - a[i]) / (2.0 * h)).collect();
        let (u1, u2) = (w, v - z[2] * w);
        assert!((zd[0] - u1).abs() < 1e-6 && (zd[1] - u2).abs() < 1e-6);
        assert!((zd[2] - z[1] * u1).abs() < 1e-6);
        // The input map recovers (v, ω) from (u₁, u₂).
        let [ve, we] = unicycle_inputs(&num(u1), &num(u2), &num(z[2]));
        assert!((value(&ve) - v).abs() < 1e-12 && (value(&we) - w).abs() < 1e-12);

        // Car: z = (x, tan φ/(ℓ cos³θ), tan θ, y), ż₃ = z₂ż₁, ż₄ = z₃ż₁.
        let l = rng.uniform(0.5, 3.0);
        let s = [
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.2, 1.2),
            rng.uniform(-0.8, 0.8),
        ];
        let zc = car_to_chained(&s, l, "start").unwrap();
        let back = chained_to_car(&zc, l);
        assert!(back.iter().zip(s).all(|(a, b)| (a - b).abs() < 1e-12));
        let kin = Kinematics::CarRearDrive { wheelbase: l };
        let mut qd = [0.0; 4];
        let (v, w) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        kin.velocity(&s, &[v, w], &mut qd);
        let at = |t: f64| {
            let p: Vec<f64> = (0..4).map(|i| s[i] + t * qd[i]).collect();
            car_to_chained(&[p[0], p[1], p[2], p[3]], l, "start").unwrap()
        };
        let (a, b) = (at(-h), at(h));
        let zd: Vec<f64> = (0..4).map(|i| (b[i] - a[i]) / (2.0 * h)).collect();
        assert!(
            (zd[2] - zc[1] * zd[0]).abs() < 1e-5,
            "{} vs {}",
            zd[2],
            zc[1] * zd[0]
        );
        assert!((zd[3] - zc[2] * zd[0]).abs() < 1e-5);
        // The input map recovers (v, ω) from u₁ = ż₁, u₂ = ż₂.
        let [ve, we] = car_inputs(&num(zd[0]), &num(zd[1]), &num(zc[1]), &num(zc[2]), l);
        assert!((value(&ve) - v).abs() < 1e-6 && (value(&we) - w).abs() < 1e-5);
    }
}

#[test]
fn input_expressions_are_checked() {
    let kin = Kinematics::Unicycle;
    let bad = Plan {
        segments: vec![Segment::expressions(vec!["sin(t".into(), "0".into()], 1.0)],
    };
    assert!(matches!(
        integrate(&bad, &kin, &[0.0; 3], 0.1),
        Err(PlanError::Expression {
            segment: 0,
            input: 0,
            ..
        })
    ));
    let free = Plan {
        segments: vec![
            Segment::constant(vec![1.0, 0.0], 1.0),
            Segment::expressions(vec!["1".into(), "x*t".into()], 1.0),
        ],
    };
    assert!(matches!(
        integrate(&free, &kin, &[0.0; 3], 0.1),
        Err(PlanError::Symbol { segment: 1, input: 1, ref symbol }) if symbol == "x"
    ));
    // An expression plan agrees with the closed form of the same constant inputs.
    let expr = Plan {
        segments: vec![Segment::expressions(
            vec!["0.5 + 0*t".into(), "0.7".into()],
            2.0,
        )],
    };
    let closed = Plan {
        segments: vec![Segment::constant(vec![0.5, 0.7], 2.0)],
    };
    let a = integrate(&expr, &kin, &[0.1, 0.2, 0.3], 1e-2).unwrap();
    let b = integrate(&closed, &kin, &[0.1, 0.2, 0.3], 1e-2).unwrap();
    assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9));
    assert!(matches!(
        integrate(&closed, &kin, &[0.0; 4], 0.1),
        Err(PlanError::StateSize {
            expected: 3,
            found: 4
        })
    ));
}
