//! The spatial algorithms (RNEA, CRBA, ABA, forward kinematics, frame Jacobian)
//! against independent routes: the two-link arm's closed forms, and for branched 3-D
//! trees with every joint kind, the kinetic and potential energy computed from the body
//! poses alone by finite differences.

use kinodyn::spatial::{
    Body, Joint, KinematicTree, Pose, RigidInertia, bias_forces, forward_dynamics,
    forward_kinematics, frame_jacobian, gravity_forces, inverse_dynamics, mass_matrix,
};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// A small reproducible generator (SplitMix64) for the test's random numbers.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn vector(&mut self, n: usize) -> DVector<f64> {
        DVector::from_fn(n, |_, _| self.next())
    }
    fn three(&mut self) -> [f64; 3] {
        [self.next(), self.next(), self.next()]
    }
}

const G: f64 = 9.81;

/// The lecture's two-link arm in the x-z plane, angles from the downward vertical,
/// both joints about y.
fn two_link() -> (KinematicTree, [f64; 7]) {
    let (l1, lc1, lc2, m1, m2, i1, i2) = (0.7, 0.3, 0.45, 1.3, 0.8, 0.05, 0.07);
    let link = |m: f64, lc: f64, i: f64| {
        RigidInertia::new(m, Vector3::new(0.0, 0.0, -lc), Matrix3::identity() * i)
    };
    let bodies = vec![
        Body::new(
            "link1",
            None,
            Joint::revolute(Vector3::y()),
            Pose::identity(),
            link(m1, lc1, i1),
        ),
        Body::new(
            "link2",
            Some(0),
            Joint::revolute(Vector3::y()),
            Pose::from_xyz_rpy([0.0, 0.0, -l1], [0.0; 3]),
            link(m2, lc2, i2),
        ),
    ];
    let tree = KinematicTree::new(bodies, Vector3::new(0.0, 0.0, -G)).unwrap();
    (tree, [l1, lc1, lc2, m1, m2, i1, i2])
}

#[test]
fn the_two_link_arm_has_the_lectures_mass_matrix_bias_and_gravity() {
    let (tree, [l1, lc1, lc2, m1, m2, i1, i2]) = two_link();
    let mut rng = Rng(7);
    for _ in 0..20 {
        let q = rng.vector(2) * 3.0;
        let qd = rng.vector(2) * 2.0;
        let c2 = q[1].cos();
        let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let expected = DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22]);
        let m = mass_matrix(&tree, &q);
        assert!((&m - &expected).norm() < 1e-12, "M = {m} vs {expected}");
        // ∂V/∂q of V = −(m1 lc1 + m2 l1) g cos q1 − m2 lc2 g cos(q1 + q2).
        let s12 = (q[0] + q[1]).sin();
        let grav = DVector::from_vec(vec![
            (m1 * lc1 + m2 * l1) * G * q[0].sin() + m2 * lc2 * G * s12,
            m2 * lc2 * G * s12,
        ]);
        assert!((gravity_forces(&tree, &q) - &grav).norm() < 1e-12);
        // C(q, q̇)q̇ with h = m2 l1 lc2 sin q2.
        let h = m2 * l1 * lc2 * q[1].sin();
        let coriolis = DVector::from_vec(vec![
            -h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            h * qd[0] * qd[0],
        ]);
        let b = bias_forces(&tree, &q, &qd);
        assert!((&b - (coriolis + &grav)).norm() < 1e-12, "b = {b}");
        // And the algorithms invert each other: ABA(q, q̇, Mq̈ + b) = q̈.
        let qdd = rng.vector(2);
        let tau = inverse_dynamics(&tree, &q, &qd, &qdd);
        assert!((&tau - (&m * &qdd + &b)).norm() < 1e-12);
        assert!((forward_dynamics(&tree, &q, &qd, &tau) - &qdd).norm() < 1e-11);
    }
}

/// A branched 3-D tree: revolute joints with signed, oblique axes and rpy origins, a
/// prismatic joint, a fixed joint carrying a mass, and full inertia tensors with rpy.
fn branched_tree(rng: &mut Rng) -> KinematicTree {
    let inertia = |rng: &mut Rng| {
        let d = [
            0.05 + 0.02 * rng.next(),
            0.06 + 0.02 * rng.next(),
            0.04 + 0.02 * rng.next(),
        ];
        // Off-diagonal terms small enough to keep the tensor positive definite.
        let off = [0.005 * rng.next(), 0.005 * rng.next(), 0.005 * rng.next()];
        RigidInertia::from_urdf(
            1.0 + 0.5 * rng.next(),
            rng.three().map(|x| 0.2 * x),
            rng.three(),
            [d[0], off[0], off[1], d[1], off[2], d[2]],
        )
    };
    let origin = |rng: &mut Rng| Pose::from_xyz_rpy(rng.three().map(|x| 0.3 * x), rng.three());
    let axis = |rng: &mut Rng| Vector3::from(rng.three());
    let bodies = vec![
        Body::new(
            "base",
            None,
            Joint::revolute(Vector3::new(0.0, 0.0, 1.0)),
            origin(rng),
            inertia(rng),
        ),
        Body::new(
            "upper",
            Some(0),
            Joint::revolute(Vector3::new(0.0, -1.0, 0.0)),
            origin(rng),
            inertia(rng),
        ),
        Body::new(
            "slider",
            Some(1),
            Joint::prismatic(axis(rng)),
            origin(rng),
            inertia(rng),
        ),
        Body::new("weld", Some(2), Joint::fixed(), origin(rng), inertia(rng)),
        Body::new(
            "wrist",
            Some(3),
            Joint::revolute(axis(rng)),
            origin(rng),
            inertia(rng),
        ),
        Body::new(
            "branch",
            Some(1),
            Joint::revolute(axis(rng)),
            origin(rng),
            inertia(rng),
        ),
        Body::new(
            "tip",
            Some(5),
            Joint::revolute(Vector3::new(-1.0, 0.0, 0.0)),
            origin(rng),
            inertia(rng),
        ),
    ];
    KinematicTree::new(bodies, Vector3::new(0.0, 0.0, -G)).unwrap()
}

/// T = Σ ½ m|ṗ_c|² + ½ ωᵀ I_c ω, from the world poses of the bodies at q ± h q̇ alone.
fn kinetic_energy_by_differences(tree: &KinematicTree, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
    let h = 1e-6;
    let plus = forward_kinematics(tree, &(q + qd * h));
    let minus = forward_kinematics(tree, &(q - qd * h));
    let here = forward_kinematics(tree, q);
    let mut t = 0.0;
    for (i, b) in tree.bodies().iter().enumerate() {
        let com = |p: &Pose| p.rotation * b.inertia.com + p.translation;
        let v = (com(&plus[i]) - com(&minus[i])) / (2.0 * h);
        let rdot = (plus[i].rotation - minus[i].rotation) / (2.0 * h);
        let w_hat = rdot * here[i].rotation.transpose();
        let w = Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]);
        let r = here[i].rotation;
        let i_world = r * b.inertia.inertia_com * r.transpose();
        t += 0.5 * b.inertia.mass * v.norm_squared() + 0.5 * w.dot(&(i_world * w));
    }
    t
}

/// V = −Σ m gᵀ p_c from the world poses.
fn potential(tree: &KinematicTree, q: &DVector<f64>) -> f64 {
    let world = forward_kinematics(tree, q);
    tree.bodies()
        .iter()
        .zip(&world)
        .map(|(b, p)| {
            -b.inertia.mass
                * tree
                    .gravity()
                    .dot(&(p.rotation * b.inertia.com + p.translation))
        })
        .sum()
}

#[test]
fn a_branched_tree_has_the_energy_of_its_bodies() {
    let mut rng = Rng(42);
    for _ in 0..5 {
        let tree = branched_tree(&mut rng);
        let n = tree.dof();
        assert_eq!(n, 6);
        for _ in 0..4 {
            let q = rng.vector(n) * 2.0;
            let qd = rng.vector(n);
            let m = mass_matrix(&tree, &q);
            assert!((&m - m.transpose()).norm() < 1e-13);
            assert!(m.clone().cholesky().is_some(), "M is positive definite");
            // ½ q̇ᵀ M q̇ is the bodies' kinetic energy.
            let t = 0.5 * qd.dot(&(&m * &qd));
            let t_fd = kinetic_energy_by_differences(&tree, &q, &qd);
            assert!(
                (t - t_fd).abs() < 1e-7 * (1.0 + t.abs()),
                "T = {t} vs {t_fd}"
            );
            // The gravity forces are ∂V/∂q.
            let g = gravity_forces(&tree, &q);
            let h = 1e-6;
            for k in 0..n {
                let mut e = DVector::zeros(n);
                e[k] = h;
                let dv = (potential(&tree, &(&q + &e)) - potential(&tree, &(&q - &e))) / (2.0 * h);
                assert!((g[k] - dv).abs() < 1e-6, "g[{k}] = {} vs {dv}", g[k]);
            }
            // b − g = Ṁq̇ − ½ ∂(q̇ᵀMq̇)/∂q (the Euler-Lagrange velocity terms).
            let mdot = (mass_matrix(&tree, &(&q + &qd * h)) - mass_matrix(&tree, &(&q - &qd * h)))
                / (2.0 * h);
            let mut expected = &mdot * &qd;
            for k in 0..n {
                let mut e = DVector::zeros(n);
                e[k] = h;
                let tp = qd.dot(&(mass_matrix(&tree, &(&q + &e)) * &qd));
                let tm = qd.dot(&(mass_matrix(&tree, &(&q - &e)) * &qd));
                expected[k] -= 0.5 * (tp - tm) / (2.0 * h);
            }
            let b = bias_forces(&tree, &q, &qd);
            assert!(
                (&b - &g - &expected).norm() < 1e-6,
                "b − g = {} vs {expected}",
                &b - &g
            );
            // RNEA, CRBA and ABA agree.
            let qdd = rng.vector(n);
            let tau = inverse_dynamics(&tree, &q, &qd, &qdd);
            assert!((&tau - (&m * &qdd + &b)).norm() < 1e-11);
            assert!((forward_dynamics(&tree, &q, &qd, &tau) - &qdd).norm() < 1e-10);
        }
    }
}

#[test]
fn the_frame_jacobian_is_the_derivative_of_the_pose() {
    let mut rng = Rng(3);
    let tree = branched_tree(&mut rng);
    let n = tree.dof();
    let q = rng.vector(n);
    let qd = rng.vector(n);
    let h = 1e-6;
    for body in 0..tree.bodies().len() {
        let jac = frame_jacobian(&tree, &q, body);
        let twist = &jac * &qd;
        let plus = forward_kinematics(&tree, &(&q + &qd * h))[body];
        let minus = forward_kinematics(&tree, &(&q - &qd * h))[body];
        let here = forward_kinematics(&tree, &q)[body];
        let v = (plus.translation - minus.translation) / (2.0 * h);
        let w_hat = (plus.rotation - minus.rotation) / (2.0 * h) * here.rotation.transpose();
        let w = Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]);
        let fd = DVector::from_vec(vec![v[0], v[1], v[2], w[0], w[1], w[2]]);
        assert!((&twist - &fd).norm() < 1e-7, "body {body}: {twist} vs {fd}");
    }
}

#[test]
fn a_tree_with_a_parent_after_its_child_is_refused() {
    let body = |p| {
        Body::new(
            "b",
            p,
            Joint::revolute(Vector3::z()),
            Pose::identity(),
            RigidInertia::zero(),
        )
    };
    let err = KinematicTree::new(vec![body(Some(0))], Vector3::zeros()).unwrap_err();
    assert!(err.to_string().contains("must come before it"), "{err}");
    let zero_axis = Body::new(
        "b",
        None,
        Joint::revolute(Vector3::zeros()),
        Pose::identity(),
        RigidInertia::zero(),
    );
    assert!(KinematicTree::new(vec![zero_axis], Vector3::zeros()).is_err());
}
