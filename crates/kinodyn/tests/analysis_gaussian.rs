//! Accessibility of dynamic models through the control form with M⁻¹ applied by
//! Gaussian elimination (`kinodyn::gaussian_control_form`), the route for n > 3:
//! the same filtration as the explicit inverse where both exist (n ≤ 3), and the
//! ranks a hand computation gives for two uncoupled arms (n = 4).

use kinodyn::analysis::analyze_with;
use kinodyn::gaussian_control_form::control_system;
use kinodyn::lie::ControlSystem;
use kinodyn::mechanics::{control_form, equations_of_motion};
use kinodyn::model::Model;
use kinodyn_sym::Symbol;

fn two_arms() -> Model {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/models/two_arms.toml"
    );
    Model::load(path).unwrap()
}

#[test]
fn elimination_and_explicit_inverse_give_the_same_accessibility() {
    let models = [
        ("planar_2link", None),
        ("planar_2link", Some("joint1_only")),
        ("acrobot", None),
        ("cart_pole", None),
        ("pendulum", None),
        ("boat", None),
    ];
    let at = [(Symbol::new("q1"), 0.4)];
    for (name, variant) in models {
        let mut model = Model::load(name).unwrap();
        if let Some(v) = variant {
            model = model.with_variant(v).unwrap();
        }
        let eom = equations_of_motion(&model).unwrap();
        let e = control_form(&eom).explicit().unwrap();
        let explicit = ControlSystem::new(e.state, e.inputs, e.f, e.g);
        let eliminated = control_system(&eom);
        let point = if model.coordinate_names().contains(&"q1") {
            Some(&at[..])
        } else {
            None
        };
        let a = analyze_with(&model, Some(&explicit), point).unwrap();
        let b = analyze_with(&model, Some(&eliminated), point).unwrap();
        let (a, b) = (a.drift.unwrap(), b.drift.unwrap());
        assert_eq!(
            a.accessibility.growth_vector, b.accessibility.growth_vector,
            "{name} {variant:?}"
        );
        assert_eq!(a.accessible, b.accessible, "{name}");
        if let (Some(la), Some(lb)) = (&a.linearization, &b.linearization) {
            for (ra, rb) in la.a.iter().zip(&lb.a).chain(la.b.iter().zip(&lb.b)) {
                for (x, y) in ra.iter().zip(rb) {
                    assert!(
                        (x - y).abs() < 1e-10 * (1.0 + x.abs()),
                        "{name}: {x} vs {y}"
                    );
                }
            }
            assert_eq!(la.rank, lb.rank, "{name}");
        }
    }
}

/// Arm A (q1, q2) actuated at the shoulder is accessible in its own 4 directions; arm B
/// is not coupled to it, so every bracket containing g has no arm-B part, and the
/// drift f adds one more direction: rank 5 of 8, reached at bracket length 3
/// (f, g; [f, g]; [f, [f, g]], [g, [f, g]]).
#[test]
fn two_uncoupled_arms_with_one_shoulder_actuated_reach_rank_five() {
    let model = two_arms();
    let eom = equations_of_motion(&model).unwrap();
    assert!(
        control_form(&eom).explicit().is_err(),
        "n = 4 has no explicit inverse"
    );
    let a = analyze_with(&model, Some(&control_system(&eom)), None).unwrap();
    let d = a.drift.unwrap();
    assert_eq!(d.accessibility.growth_vector, [2, 3, 5]);
    assert!(!d.accessible);
}

/// With every joint actuated, g spans the velocity directions (M⁻¹B is invertible)
/// and [f, gⱼ] = (−M⁻¹Bⱼ, …) the position directions: growth (m + 1, 2n) = (5, 8).
#[test]
fn two_fully_actuated_arms_are_accessible_at_bracket_length_two() {
    let model = two_arms().with_variant("all_actuated").unwrap();
    let eom = equations_of_motion(&model).unwrap();
    let a = analyze_with(&model, Some(&control_system(&eom)), None).unwrap();
    let d = a.drift.unwrap();
    assert_eq!(d.accessibility.growth_vector, [5, 8]);
    assert!(d.accessible);
}
