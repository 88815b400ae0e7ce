//! The dynamic extension (`--variant dynamic`) through show, derive, eval and analyze:
//! x = (q, v), inputs a = v̇, ẋ = (G(q)v, a).

mod common;

use common::{close, failure, json, numbers};

#[test]
fn show_derive_and_analyze_name_the_extended_state() {
    let s = json(&["show", "car_rwd", "--variant", "dynamic"]);
    assert_eq!(s["kind"], "dynamic_extension");
    assert_eq!(s["inputs"], serde_json::json!(["v_dot", "omega_dot"]));
    let d = json(&["derive", "unicycle", "--variant", "dynamic"]);
    assert_eq!(
        d["state"],
        serde_json::json!(["x", "y", "theta", "v", "omega"])
    );
    assert_eq!(d["inputs"], serde_json::json!(["v_dot", "omega_dot"]));
    assert_eq!(d["xdot"][3], "v_dot");
    let a = json(&["analyze", "car_fwd", "--variant", "dynamic"]);
    assert_eq!(a["growth_vector"], serde_json::json!([2, 3, 4]));
    assert_eq!(
        a["accessibility_growth_vector"],
        serde_json::json!([3, 4, 5, 6])
    );
    assert_eq!(a["accessible"], true);
    assert_eq!(a["accessibility_method"]["fields"], "explicit");
}

#[test]
fn eval_takes_q_v_and_the_accelerations() {
    let j = json(&[
        "eval",
        "car_rwd",
        "--variant",
        "dynamic",
        "--q",
        "1,2,0.5,0.3",
        "--v",
        "2,-1",
        "--u",
        "0.25,4",
    ]);
    let (th, phi) = (0.5f64, 0.3f64);
    let want = [
        2.0 * th.cos(),
        2.0 * th.sin(),
        2.0 * phi.tan() / 2.5,
        -1.0,
        0.25,
        4.0,
    ];
    close(&numbers(&j["xdot"]), &want, 1e-14);
    for flag in ["--qdot", "--qddot"] {
        let (code, err) = failure(&[
            "eval",
            "unicycle",
            "--variant",
            "dynamic",
            "--q",
            "0,0,0",
            flag,
            "1,2,3",
        ]);
        assert_eq!(code, 2, "{flag}");
        assert!(err.contains(flag), "{err}");
    }
}
