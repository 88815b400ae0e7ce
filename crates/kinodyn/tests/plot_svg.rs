//! The pictures' SVG structure (snapshots of an outline: the viewBox, the groups,
//! the number of elements of each kind, and every text — not coordinates), their
//! determinism, the equal scale of the path picture, and the errors.

use kinodyn::plot::{
    self, Data, PathOptions, PlotError, TrajectoryOptions, Vehicle, configuration_svg, path_svg,
    time_series_svg, trajectory_svg,
};
use std::collections::BTreeMap;

/// A unicycle turning at ω = 0.5 rad/s with v = 1 m/s for 4 s, in closed form:
/// x = 2 sin(t/2), y = 2(1 − cos(t/2)), θ = t/2.
fn arc() -> Data {
    let t: Vec<f64> = (0..=80).map(|k| k as f64 * 0.05).collect();
    let x = t.iter().map(|t| 2.0 * (t / 2.0).sin()).collect();
    let y = t.iter().map(|t| 2.0 * (1.0 - (t / 2.0).cos())).collect();
    let th = t.iter().map(|t| t / 2.0).collect();
    let n = t.len();
    Data::new(
        vec!["t", "x", "y", "theta", "v", "omega"]
            .into_iter()
            .map(String::from)
            .collect(),
        vec![t, x, y, th, vec![1.0; n], vec![0.5; n]],
    )
}

/// The attribute `name` of a tag's text.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    Some(&tag[i..i + tag[i..].find('"')?])
}

/// The outline of an SVG document: viewBox, group classes in order, the count of
/// each element kind, and the texts in order.
fn outline(svg: &str) -> String {
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut groups = Vec::new();
    let mut texts = Vec::new();
    let mut view_box = String::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let end = rest.find('>').expect("tags close");
        let tag = &rest[..end];
        if tag.starts_with('/') || tag.starts_with('!') {
            rest = &rest[end..];
            continue;
        }
        let kind = tag.split([' ', '/']).next().unwrap_or("").to_string();
        match kind.as_str() {
            "svg" => view_box = attr(tag, "viewBox").unwrap_or("").to_string(),
            "g" => groups.push(attr(tag, "class").unwrap_or("").to_string()),
            "text" => {
                let body = &rest[end + 1..];
                texts.push(body[..body.find("</text>").expect("text closes")].to_string());
            }
            _ => {}
        }
        *counts.entry(kind).or_default() += 1;
        rest = &rest[end..];
    }
    let counts: Vec<String> = counts.iter().map(|(k, v)| format!("{k}={v}")).collect();
    format!(
        "viewBox: {view_box}\ngroups: {}\nelements: {}\ntexts: {}\n",
        groups.join(" | "),
        counts.join(", "),
        texts.join(" | ")
    )
}

#[test]
fn path_picture_structure() {
    let d = arc();
    let mut o = PathOptions::new(&d);
    o.goal = Some([2.0 * 2f64.sin(), 2.0 * (1.0 - 2f64.cos()), 2.0]);
    insta::assert_snapshot!(outline(&path_svg(&d, &o).unwrap()));
}

#[test]
fn car_path_picture_structure() {
    let d = arc();
    let mut o = PathOptions::new(&d);
    o.vehicle = Vehicle::Car { wheelbase: 0.5 };
    insta::assert_snapshot!(outline(&path_svg(&d, &o).unwrap()));
}

#[test]
fn configuration_picture_structure() {
    insta::assert_snapshot!(outline(
        &configuration_svg(&arc(), ["x", "y", "theta"]).unwrap()
    ));
}

#[test]
fn time_series_picture_structure() {
    insta::assert_snapshot!(outline(
        &time_series_svg(&arc(), &["theta", "v", "omega"]).unwrap()
    ));
}

#[test]
fn trajectory_picture_structure() {
    let opts = TrajectoryOptions {
        title: Some("arc".into()),
        ..Default::default()
    };
    let drawing = trajectory_svg(&arc(), &opts).unwrap();
    let kinds: Vec<&str> = drawing.pictures.iter().map(|p| p.kind).collect();
    assert_eq!(kinds, ["path", "configuration", "time_series"]);
    assert_eq!(
        drawing.pictures[2].columns,
        ["t", "x", "y", "theta", "v", "omega"]
    );
    insta::assert_snapshot!(outline(&drawing.svg));
}

#[test]
fn data_without_a_pose_gets_time_series_only() {
    let d = Data::new(
        vec!["t".into(), "q1".into()],
        vec![vec![0.0, 1.0], vec![0.5, -0.5]],
    );
    let drawing = trajectory_svg(&d, &TrajectoryOptions::default()).unwrap();
    assert_eq!(drawing.pictures.len(), 1);
    assert_eq!(drawing.pictures[0].kind, "time_series");
    // a column without a known unit is titled by its name alone
    assert!(drawing.svg.contains(">q1</text>"));
    assert!(drawing.svg.contains(">t (s)</text>"));
}

#[test]
fn the_same_data_gives_the_same_bytes() {
    let a = trajectory_svg(&arc(), &TrajectoryOptions::default()).unwrap();
    let b = trajectory_svg(&arc(), &TrajectoryOptions::default()).unwrap();
    assert_eq!(a.svg.as_bytes(), b.svg.as_bytes());
}

/// The page positions of the vertical and horizontal grid lines of the first
/// `grid` group.
fn grid_lines(svg: &str) -> (Vec<f64>, Vec<f64>) {
    let g = &svg[svg.find("<g class=\"grid\">").unwrap()..];
    let g = &g[..g.find("</g>").unwrap()];
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for line in g.lines().filter(|l| l.starts_with("<line")) {
        let v = |n| attr(line, n).unwrap().parse::<f64>().unwrap();
        if v("x1") == v("x2") {
            xs.push(v("x1"));
        } else {
            ys.push(v("y1"));
        }
    }
    (xs, ys)
}

#[test]
fn the_path_is_drawn_at_equal_scale() {
    // both axes tick at the same data step, so equal scale means equal pixel spacing
    let d = arc();
    let svg = path_svg(&d, &PathOptions::new(&d)).unwrap();
    let (xs, ys) = grid_lines(&svg);
    let dx = xs[1] - xs[0];
    let dy = ys[1] - ys[0];
    assert!(xs.len() > 2 && ys.len() > 2);
    assert!((dx - dy.abs()).abs() < 0.02, "{dx} vs {dy}");
}

#[test]
fn unknown_columns_are_named() {
    let d = arc();
    let e = configuration_svg(&d, ["x", "y", "psi"]).unwrap_err();
    assert_eq!(
        e,
        PlotError::UnknownColumn {
            role: "config",
            name: "psi".into(),
            available: "t, x, y, theta, v, omega".into(),
        }
    );
    let opts = TrajectoryOptions {
        series: Some(vec!["nope".into()]),
        ..Default::default()
    };
    assert!(matches!(
        trajectory_svg(&d, &opts),
        Err(PlotError::UnknownColumn { role: "series", .. })
    ));
}

#[test]
fn non_finite_samples_break_the_curve_without_failing() {
    let d = Data::new(
        vec!["t".into(), "x".into()],
        vec![vec![0.0, 1.0, 2.0, 3.0], vec![0.0, f64::NAN, 1.0, 2.0]],
    );
    let svg = plot::time_series_svg(&d, &["x"]).unwrap();
    assert!(!svg.contains("NaN"));
}
