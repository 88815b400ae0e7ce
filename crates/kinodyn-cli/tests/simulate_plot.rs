//! `kinodyn simulate --plot FILE.svg`: the run drawn as `kinodyn plot` draws the same
//! trajectory saved with `--out`.

mod common;

use common::{failure, json};

#[test]
fn the_plot_of_a_run_has_the_pictures_of_its_saved_trajectory() {
    let dir = std::env::temp_dir().join(format!("kinodyn-simulate-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (svg, csv) = (dir.join("run.svg"), dir.join("run.csv"));
    let (svg, csv) = (svg.to_str().unwrap(), csv.to_str().unwrap());
    let run = json(&[
        "simulate", "unicycle", "--x0", "0,0,0", "--u", "1,0.5", "--tf", "2", "--plot", svg,
        "--out", csv,
    ]);
    assert_eq!(run["plot"]["file"], svg);
    let text = std::fs::read_to_string(svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    let again = json(&["plot", csv, "-o", dir.join("again.svg").to_str().unwrap()]);
    assert_eq!(run["plot"]["pictures"], again["pictures"]);
    let kinds: Vec<&str> = run["plot"]["pictures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["path", "configuration", "time_series"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_batch_is_not_plotted() {
    let (code, e) = failure(&[
        "simulate", "pendulum", "--x0", "1,0", "--tf", "1", "--batch", "2", "--plot", "x.svg",
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--plot x.svg"), "{e}");
}
