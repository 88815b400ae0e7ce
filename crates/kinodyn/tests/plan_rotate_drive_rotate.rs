//! The unicycle's rotate–drive–rotate plans: reach the goal, respect the bounds and
//! the no-slip constraint, handle the degenerate cases.

mod plan_support;

use kinodyn::plan::{
    Kinematics, PlanError, SegmentInputs, UnicycleBounds, integrate, pose_error,
    rotate_drive_rotate, sample,
};
use plan_support::Rng;
use std::f64::consts::PI;

fn constant(inputs: &SegmentInputs) -> &[f64] {
    match inputs {
        SegmentInputs::Constant(u) => u,
        SegmentInputs::Expressions(_) => panic!("rotate-drive-rotate gives constant inputs"),
    }
}

#[test]
fn random_poses_reach_the_goal_within_bounds() {
    let mut rng = Rng::new(1);
    for _ in 0..250 {
        let (start, goal) = (rng.pose(10.0), rng.pose(10.0));
        let bounds = UnicycleBounds {
            v_max: rng.uniform(0.2, 3.0),
            omega_max: rng.uniform(0.2, 3.0),
        };
        let plan = rotate_drive_rotate(&start, &goal, bounds).unwrap();
        assert!(plan.segments.len() <= 3);
        let mut turned = 0.0;
        for seg in &plan.segments {
            let u = constant(&seg.inputs);
            assert!(u[0].abs() <= bounds.v_max && u[1].abs() <= bounds.omega_max);
            // Each segment is a pure turn or a pure drive, at its bound.
            assert!(u[0] == 0.0 || u[1] == 0.0);
            turned += u[1].abs() * seg.duration;
            if u[1] != 0.0 {
                assert!(u[1].abs() * seg.duration <= PI + 1e-12, "shortest turn");
            }
        }
        // The drive takes the straight-line distance at v_max.
        let d = (goal[0] - start[0]).hypot(goal[1] - start[1]);
        assert!((plan.duration() - d / bounds.v_max - turned / bounds.omega_max).abs() < 1e-9);
        let q = integrate(&plan, &Kinematics::Unicycle, &start, 0.1).unwrap();
        let err = pose_error(&[q[0], q[1], q[2]], &goal);
        assert!(err < 1e-9, "error {err} from {start:?} to {goal:?}");
    }
}

/// ẋ sin θ − ẏ cos θ = 0 along the integrated path, with the velocity taken by central
/// differences of the closed-form flow (not from the kinematics).
#[test]
fn path_satisfies_the_no_slip_constraint() {
    let mut rng = Rng::new(2);
    let kin = Kinematics::Unicycle;
    for _ in 0..40 {
        let (start, goal) = (rng.pose(5.0), rng.pose(5.0));
        let plan = rotate_drive_rotate(&start, &goal, UnicycleBounds::default()).unwrap();
        let mut q0 = start.to_vec();
        for seg in &plan.segments {
            let u = constant(&seg.inputs);
            let h = 1e-5;
            for k in 1..10 {
                let tau = seg.duration * k as f64 / 10.0;
                let a = kin.constant_input_flow(&q0, u, tau - h).unwrap();
                let b = kin.constant_input_flow(&q0, u, tau + h).unwrap();
                let q = kin.constant_input_flow(&q0, u, tau).unwrap();
                let (xd, yd) = ((b[0] - a[0]) / (2.0 * h), (b[1] - a[1]) / (2.0 * h));
                let slip = xd * q[2].sin() - yd * q[2].cos();
                assert!(slip.abs() < 1e-7, "slip {slip}");
                // The speed along the heading is v.
                let along = xd * q[2].cos() + yd * q[2].sin();
                assert!((along - u[0]).abs() < 1e-7);
            }
            q0 = kin.constant_input_flow(&q0, u, seg.duration).unwrap();
        }
        // The sampled path ends where the plan does.
        let samples = sample(&plan, &kin, &start, 0.05).unwrap();
        let last = &samples.last().unwrap().1;
        assert!(pose_error(&[last[0], last[1], last[2]], &goal) < 1e-9);
    }
}

#[test]
fn same_position_is_one_shortest_turn() {
    let b = UnicycleBounds::default();
    let plan = rotate_drive_rotate(&[1.0, 2.0, 3.0], &[1.0, 2.0, -3.0], b).unwrap();
    assert_eq!(plan.segments.len(), 1);
    // From 3 to −3 the short way is +(2π − 6) rad, counterclockwise.
    let u = constant(&plan.segments[0].inputs);
    assert_eq!(u, &[0.0, 1.0]);
    assert!((plan.segments[0].duration - (2.0 * PI - 6.0)).abs() < 1e-12);
    // Same pose: nothing to do.
    let plan = rotate_drive_rotate(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0 + 2.0 * PI], b).unwrap();
    assert!(plan.segments.len() <= 1 && plan.duration() < 1e-12);
}

#[test]
fn zero_turns_are_left_out() {
    let b = UnicycleBounds {
        v_max: 2.0,
        omega_max: 0.5,
    };
    // Already facing the goal, arriving with the goal heading: one drive.
    let plan = rotate_drive_rotate(&[0.0, 0.0, 0.0], &[3.0, 0.0, 0.0], b).unwrap();
    assert_eq!(plan.segments.len(), 1);
    assert_eq!(constant(&plan.segments[0].inputs), &[2.0, 0.0]);
    assert_eq!(plan.segments[0].duration, 1.5);
    // Facing the goal, another heading at the end: drive then turn (−π/2 at 0.5 rad/s).
    let plan = rotate_drive_rotate(&[0.0, 0.0, PI / 2.0], &[0.0, 4.0, 0.0], b).unwrap();
    assert_eq!(plan.segments.len(), 2);
    assert_eq!(constant(&plan.segments[1].inputs), &[0.0, -0.5]);
    assert!((plan.segments[1].duration - PI).abs() < 1e-12);
}

#[test]
fn bad_input_is_a_typed_error() {
    let b = UnicycleBounds {
        v_max: 0.0,
        omega_max: 1.0,
    };
    assert!(matches!(
        rotate_drive_rotate(&[0.0; 3], &[1.0, 0.0, 0.0], b),
        Err(PlanError::Parameter { name: "v_max", .. })
    ));
    assert!(matches!(
        rotate_drive_rotate(&[0.0; 3], &[f64::NAN, 0.0, 0.0], UnicycleBounds::default()),
        Err(PlanError::NonFinitePose { which: "goal" })
    ));
}
