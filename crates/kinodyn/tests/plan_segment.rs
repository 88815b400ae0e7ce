//! Plans as the `steer` JSON: `{"segments": [{"inputs": [...], "duration": T}]}` with
//! inputs numbers or expression strings; and the closed-form flows against RK4.

use kinodyn::plan::{Kinematics, Plan, Segment, integrate};

#[test]
fn plan_json_has_the_contract_shape_and_round_trips() {
    let plan = Plan {
        segments: vec![
            Segment::constant(vec![1.0, 0.0], 2.5),
            Segment::expressions(vec!["sin(t)".into(), "cos(2*t)".into()], 1.0),
        ],
    };
    let v = serde_json::to_value(&plan).unwrap();
    let expected: serde_json::Value = serde_json::from_str(
        r#"{"segments": [{"inputs": [1.0, 0.0], "duration": 2.5},
                         {"inputs": ["sin(t)", "cos(2*t)"], "duration": 1.0}]}"#,
    )
    .unwrap();
    assert_eq!(v, expected);
    let back: Plan = serde_json::from_value(v).unwrap();
    assert_eq!(back, plan);
}

/// Constant-input segments in closed form agree with RK4 of the same segment given as
/// expressions (which the integrator cannot take in closed form).
#[test]
fn closed_form_flows_agree_with_rk4() {
    let cases = [
        (Kinematics::Unicycle, vec![0.3, -0.4, 1.1], [0.8, -1.3]),
        (
            Kinematics::CarRearDrive { wheelbase: 2.0 },
            vec![0.3, -0.4, 1.1, 0.4],
            [0.8, 0.0],
        ),
        (
            Kinematics::CarRearDrive { wheelbase: 2.0 },
            vec![0.3, -0.4, 1.1, 0.4],
            [0.0, -0.7],
        ),
        (
            Kinematics::CarFrontDrive { wheelbase: 1.5 },
            vec![0.3, -0.4, 1.1, -0.5],
            [-1.2, 0.0],
        ),
        (
            Kinematics::Chained { n: 5 },
            vec![0.3, -0.4, 1.1, 0.2, -0.9],
            [0.6, -1.1],
        ),
    ];
    for (kin, q0, u) in cases {
        let closed = Plan {
            segments: vec![Segment::constant(u.to_vec(), 1.7)],
        };
        let varying = Plan {
            segments: vec![Segment::expressions(
                vec![format!("{} + 0*t", u[0]), format!("{} + 0*t", u[1])],
                1.7,
            )],
        };
        let a = integrate(&closed, &kin, &q0, 1e-3).unwrap();
        let b = integrate(&varying, &kin, &q0, 1e-3).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-10, "{kin:?}: {a:?} vs {b:?}");
        }
    }
}
