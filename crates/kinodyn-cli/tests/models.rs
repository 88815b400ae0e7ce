//! `kinodyn models` and `kinodyn show`, checked against the library's model loader.

mod common;

use common::{failure, json, stdout};
use kinodyn::model::{Model, builtin};

#[test]
fn models_lists_every_builtin_with_its_title() {
    let out = stdout(&["models"]);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 10, "{out}");
    for ((name, title), line) in builtin::list().iter().zip(&lines) {
        let (n, t) = line.split_once(' ').expect("name, then title");
        assert_eq!(n, *name);
        assert_eq!(t.trim(), title);
    }
    let j = json(&["models"]);
    let models = j["models"].as_array().expect("a list");
    assert_eq!(models.len(), 10);
    for m in models {
        let name = m["name"].as_str().expect("a name");
        let model = Model::load(name).expect("a built-in loads");
        assert_eq!(m["title"], model.title());
        assert_eq!(m["kind"], model.kind().as_str());
    }
    assert_eq!(models[0]["kind"], "kinematic");
}

#[test]
fn show_prints_the_file() {
    for b in builtin::ALL {
        let text = stdout(&["show", b.name]);
        assert_eq!(text.trim_end(), b.text.trim_end(), "{}", b.name);
    }
}

#[test]
fn show_json_of_every_builtin_describes_it() {
    for b in builtin::ALL {
        let m = Model::load(b.name).expect("a built-in loads");
        let j = json(&["show", b.name]);
        assert_eq!(j["name"], b.name);
        assert_eq!(j["title"], m.title());
        assert_eq!(j["source"].as_str(), m.source());
        assert_eq!(j["kind"], m.kind().as_str());
        assert_eq!(j["text"], b.text);
        let coords: Vec<&str> = j["coordinates"]
            .as_array()
            .expect("a list")
            .iter()
            .map(|c| c["name"].as_str().expect("a name"))
            .collect();
        assert_eq!(coords, m.coordinate_names(), "{}", b.name);
        let params = j["parameters"].as_array().expect("a list");
        assert_eq!(params.len(), m.parameters().len());
        for (p, want) in params.iter().zip(m.parameters()) {
            assert_eq!(p["name"], want.name.as_str());
            assert_eq!(p["value"].as_f64(), Some(want.value));
            assert_eq!(p["unit"].as_str(), want.unit.as_deref());
        }
        assert!(j["inputs"].is_array());
    }
    let j = json(&["show", "unicycle"]);
    assert_eq!(j["inputs"], serde_json::json!(["v", "omega"]));
    assert_eq!(j["coordinates"][2]["kind"], "angle");
    assert_eq!(j["coordinates"][0]["kind"], "length");
}

#[test]
fn show_says_which_variant_and_parameters_apply() {
    let text = stdout(&[
        "show",
        "planar_2link",
        "--variant",
        "joint1_only",
        "--param",
        "l1=2",
    ]);
    let first = text.lines().next().expect("a first line");
    assert!(
        first.starts_with('#') && first.contains("`joint1_only`"),
        "{first}"
    );
    assert!(text.contains("# parameter l1 = 2"), "{text}");
    // The rest is the file, still valid TOML.
    assert!(Model::from_str(&text, "shown.toml").is_ok());
    let j = json(&[
        "show",
        "planar_2link",
        "--variant",
        "joint1_only",
        "--param",
        "l1=2,m2=-pi",
    ]);
    assert_eq!(j["variant"], "joint1_only");
    assert_eq!(j["parameters"][0]["value"].as_f64(), Some(2.0));
    assert_eq!(j["parameters"][5]["name"], "m2");
    assert_eq!(
        j["parameters"][5]["value"].as_f64(),
        Some(-std::f64::consts::PI)
    );
}

#[test]
fn show_with_a_variant_prints_the_merged_model() {
    let text = stdout(&[
        "show",
        "planar_2link",
        "--variant",
        "joint1_only",
        "--param",
        "l1=2",
    ]);
    assert!(!text.contains("[variants"), "{text}");
    let shown = Model::from_str(&text, "shown.toml").expect("the merged model loads");
    let want = Model::load("planar_2link")
        .unwrap()
        .with_variant("joint1_only")
        .unwrap();
    // The variant's B (torque at joint 1 only) and the --param value are in the file.
    let b = shown.input_matrix().expect("a dynamic model");
    let want_b = want.input_matrix().unwrap();
    for (r, w) in b.iter().zip(want_b) {
        for (x, y) in r.iter().zip(w) {
            assert!(kinodyn_sym::equivalent(x, y), "{x} vs {y}");
        }
    }
    assert_eq!(shown.parameters()[0].value, 2.0);
    let j = json(&["show", "car_rwd", "--variant", "dynamic"]);
    let merged = j["merged"].as_str().expect("a merged text");
    let m = Model::from_str(merged, "merged.toml").expect("it loads");
    assert_eq!(m.kind().as_str(), "dynamic_extension");
}

#[test]
fn a_model_file_with_a_syntax_error_shows_file_line_and_column() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let path = dir.join("syntax_error.toml");
    std::fs::write(
        &path,
        "[coordinates]\nx = {}\n[kinematics]\nG = [[\"cos(\", 1]]\n",
    )
    .expect("a temporary file");
    let p = path.to_str().expect("a UTF-8 path");
    for cmd in ["show", "derive"] {
        let (code, err) = failure(&[cmd, p]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(&format!("{p}:4:12")), "{err}");
        // The offending line is echoed, with a label under the column.
        assert!(err.contains("G = [[\"cos(\", 1]]"), "{err}");
        assert!(err.contains("expected a number"), "{err}");
    }
    let path = dir.join("toml_error.toml");
    std::fs::write(&path, "[coordinates]\nx = {\n").expect("a temporary file");
    let p = path.to_str().expect("a UTF-8 path");
    let (code, err) = failure(&["eval", p, "--q", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains(&format!("{p}:2:6")), "{err}");
}

#[test]
fn unknown_model_variant_and_parameter_are_named() {
    let (code, err) = failure(&["show", "unicyle"]);
    assert_eq!(code, 2);
    assert!(err.contains("unicyle") && err.contains("unicycle"), "{err}");
    let (code, err) = failure(&["show", "planar_2link", "--variant", "both"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--variant") && err.contains("joint1_only"),
        "{err}"
    );
    let (code, err) = failure(&["show", "car_rwd", "--param", "l=2,l3=1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--param") && err.contains("`l3`"), "{err}");
    let (code, err) = failure(&["show", "car_rwd", "--param", "l=2*"]);
    assert_eq!(code, 2);
    assert!(err.contains("--param") && err.contains("column"), "{err}");
    let (code, err) = failure(&["show", "car_rwd", "--param", "l=phi"]);
    assert_eq!(code, 2);
    assert!(err.contains("--param") && err.contains("`phi`"), "{err}");
    let (code, err) = failure(&["show", "car_rwd", "--param", "l"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--param") && err.contains("NAME=VALUE"),
        "{err}"
    );
}
