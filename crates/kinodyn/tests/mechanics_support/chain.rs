//! The n-link planar chain under gravity as a model file with bodies.
//!
//! Joint angles q1..qn from the downward vertical, each relative to the previous link;
//! link k has mass mk, inertia Ik about its centre of mass, length lk and its centre
//! of mass at lck from its joint; θk = q1 + … + qk and the centre of mass is at
//! pk = Σ_{j<k} lj (sin θj, −cos θj) + lck (sin θk, −cos θk). Every joint is actuated.

/// The model-file text of the n-link chain.
pub fn chain_toml(n: usize) -> String {
    let mut s = format!("format = 1\nname = \"chain{n}\"\n[coordinates]\n");
    for k in 1..=n {
        s += &format!("q{k} = {{ kind = \"angle\" }}\n");
    }
    s += "[parameters]\ng = 9.81\n";
    for k in 1..=n {
        let f = k as f64;
        s += &format!(
            "m{k} = {}\nI{k} = {}\nl{k} = {}\nlc{k} = {}\n",
            1.0 + 0.1 * f,
            0.08 + 0.01 * f,
            1.0 - 0.05 * f,
            0.5 - 0.02 * f
        );
    }
    let inputs: Vec<String> = (1..=n).map(|k| format!("\"tau{k}\"")).collect();
    s += &format!("[inputs]\nnames = [{}]\n", inputs.join(", "));
    let rows: Vec<String> = (0..n)
        .map(|i| {
            let r: Vec<&str> = (0..n).map(|j| if i == j { "1" } else { "0" }).collect();
            format!("[{}]", r.join(", "))
        })
        .collect();
    s += &format!(
        "[dynamics]\ngravity = [0, \"-g\"]\ninput_matrix = [{}]\n",
        rows.join(", ")
    );
    let theta = |k: usize| {
        (1..=k)
            .map(|j| format!("q{j}"))
            .collect::<Vec<_>>()
            .join(" + ")
    };
    for k in 1..=n {
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for j in 1..k {
            x.push(format!("l{j}*sin({})", theta(j)));
            y.push(format!("-l{j}*cos({})", theta(j)));
        }
        x.push(format!("lc{k}*sin({})", theta(k)));
        y.push(format!("-lc{k}*cos({})", theta(k)));
        s += &format!(
            "[[bodies]]\nname = \"link{k}\"\nmass = \"m{k}\"\ninertia = \"I{k}\"\nangle = \"{}\"\nposition = [\"{}\", \"{}\"]\n",
            theta(k),
            x.join(" + "),
            y.join(" ")
        );
    }
    s
}
