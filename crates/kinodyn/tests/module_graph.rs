//! No import circles: in each crate (kinodyn-sym, kinodyn-jit, kinodyn, kinodyn-cli,
//! and the Python package's kinodyn-py, a workspace of its own whose sources are
//! read here all the same) the modules, one per source file, depend on each other without a
//! cycle.
//!
//! The graph is read from the sources. A module depends on the module that *defines*
//! what it names: `use crate::a::b::X`, `use super::X`, `use child::X` and paths in the
//! code (`crate::a::f(…)`, `super::x::Y`, `child::g(…)`, `alias::h(…)` for a module
//! imported as `alias`) are resolved through the modules on the path, and through
//! `use` re-exports, to the file where `X` is declared (`fn`, `struct`, `enum`,
//! `trait`, `type`, `const`, `static`, `macro_rules!` at the file's top level). A
//! re-export that the module's own code never mentions (`pub use child::X` in a
//! `mod.rs` that is only a facade) is no dependency; an import is one when its name
//! appears in the code outside the `use` declarations. Paths into other crates are
//! left out (cargo keeps the crates acyclic).
//!
//! Test code is left out: an item under `#[cfg(test)]` (the `mod tests { … }` of a
//! file, a test-only `use`, a test-only `mod x;` with its file), since unit tests may
//! reach anywhere. Comments and string literals are blanked before reading.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// One module: its path in the crate, its file, and what the file declares.
#[derive(Debug, Default)]
struct Module {
    path: Vec<String>,
    /// The code without comments, strings, test items and `use` declarations.
    code: String,
    /// The names of its child modules (`mod x;`, not test-only).
    children: BTreeSet<String>,
    /// The names its top level declares.
    items: BTreeSet<String>,
    /// Its `use` declarations, flattened: the name brought in (`*` for a glob) and the
    /// path as written.
    imports: Vec<(String, Vec<String>)>,
}

/// The characters of `text` with comments, string and character literals replaced
/// by spaces (newlines kept), lifetimes kept.
fn blank(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let space = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    space(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if c[i] == 'r'
            && (next == Some('"')
                || (next == Some('#') && c.get(i + 2) == Some(&'"')
                    || next == Some('#') && c.get(i + 2) == Some(&'#')))
            && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        {
            // r"…" or r#"…"#
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            j += 1; // the opening quote
            loop {
                if j >= c.len() {
                    break;
                }
                if c[j] == '"' && (1..=hashes).all(|h| c.get(j + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                space(&mut out, c[j]);
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c[i] == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    i += 1;
                }
                if i < c.len() {
                    space(&mut out, c[i]);
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c[i] == '\'' {
            if next == Some('\\') {
                // '\n', '\'', '\u{…}'
                let mut j = i + 2;
                while j < c.len() && c[j] != '\'' {
                    j += 1;
                }
                if c.get(i + 2) == Some(&'\'') {
                    j = i + 3;
                    while j < c.len() && c[j] != '\'' {
                        j += 1;
                    }
                }
                out.push_str("' '");
                i = j + 1;
            } else if c.get(i + 2) == Some(&'\'') {
                out.push_str("' '");
                i += 3;
            } else {
                out.push('\'');
                i += 1;
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// The end (exclusive) of the item starting at byte `start` of `code`: after its
/// first `;` outside brackets, or after the block of its first `{`.
fn item_end(code: &[u8], start: usize) -> usize {
    let mut depth = 0i32;
    let mut i = start;
    while i < code.len() {
        match code[i] {
            b'(' | b'[' => depth += 1,
            b')' | b']' => depth -= 1,
            b';' if depth == 0 => return i + 1,
            b'{' if depth == 0 => {
                let mut braces = 0;
                while i < code.len() {
                    match code[i] {
                        b'{' => braces += 1,
                        b'}' => {
                            braces -= 1;
                            if braces == 0 {
                                return i + 1;
                            }
                        }
                        _ => {}
                    }
                    i += 1;
                }
                return code.len();
            }
            _ => {}
        }
        i += 1;
    }
    code.len()
}

/// `code` without the items under `#[cfg(test)]`, and the names of the test-only
/// child modules (`#[cfg(test)] mod x;`).
fn without_tests(code: &str) -> (String, BTreeSet<String>) {
    let mut out = code.as_bytes().to_vec();
    let mut test_children = BTreeSet::new();
    let mut from = 0;
    while let Some(at) = code[from..].find("#[cfg(test)]").map(|k| k + from) {
        let mut start = at + "#[cfg(test)]".len();
        // Further attributes of the same item.
        loop {
            let rest = code[start..].trim_start();
            let skipped = code.len() - start - rest.len();
            if rest.starts_with("#[") {
                start += skipped + item_end_bracket(rest.as_bytes());
            } else {
                start += skipped;
                break;
            }
        }
        let end = item_end(code.as_bytes(), start);
        let item = &code[start..end];
        let words: Vec<&str> = item
            .split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .filter(|w| !w.is_empty())
            .collect();
        if let Some(k) = words.iter().position(|w| *w == "mod") {
            if item.trim_end().ends_with(';') {
                if let Some(name) = words.get(k + 1) {
                    test_children.insert((*name).to_string());
                }
            }
        }
        for b in &mut out[at..end] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
        from = end;
    }
    (String::from_utf8(out).unwrap(), test_children)
}

/// The length of the attribute `#[…]` at the start of `s`.
fn item_end_bracket(s: &[u8]) -> usize {
    let mut depth = 0;
    for (i, &b) in s.iter().enumerate() {
        match b {
            b'[' => depth += 1,
            b']' => {
                depth -= 1;
                if depth == 0 {
                    return i + 1;
                }
            }
            _ => {}
        }
    }
    s.len()
}

/// The words and `::`, `{`, `}`, `,`, `*` of a `use` tree, in order.
fn tree_tokens(tree: &str) -> Vec<String> {
    let mut tokens = Vec::new();
    let mut word = String::new();
    let mut chars = tree.chars().peekable();
    while let Some(ch) = chars.next() {
        if ch.is_alphanumeric() || ch == '_' {
            word.push(ch);
            continue;
        }
        if !word.is_empty() {
            tokens.push(std::mem::take(&mut word));
        }
        match ch {
            ':' if chars.peek() == Some(&':') => {
                chars.next();
                tokens.push("::".into());
            }
            '{' | '}' | ',' | '*' => tokens.push(ch.to_string()),
            _ => {}
        }
    }
    if !word.is_empty() {
        tokens.push(word);
    }
    tokens
}

/// The imports of a `use` tree: each name brought in and its path.
fn flatten(tokens: &[String], prefix: &[String], out: &mut Vec<(String, Vec<String>)>) {
    // Split at top-level commas.
    let mut depth = 0;
    let mut start = 0;
    let mut parts = Vec::new();
    for (i, t) in tokens.iter().enumerate() {
        match t.as_str() {
            "{" => depth += 1,
            "}" => depth -= 1,
            "," if depth == 0 => {
                parts.push(&tokens[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&tokens[start..]);
    for part in parts {
        let mut path = prefix.to_vec();
        let mut i = 0;
        let mut alias = None;
        while i < part.len() {
            match part[i].as_str() {
                "::" => {}
                "{" => {
                    let inner = &part[i + 1..part.len() - 1];
                    flatten(inner, &path, out);
                    path.clear();
                    break;
                }
                "*" => {
                    out.push(("*".into(), path.clone()));
                    path.clear();
                    break;
                }
                "as" => {
                    alias = part.get(i + 1).cloned();
                    break;
                }
                w => path.push(w.to_string()),
            }
            i += 1;
        }
        if path.is_empty() {
            continue;
        }
        if path.last().map(String::as_str) == Some("self") {
            path.pop();
        }
        let name = alias.unwrap_or_else(|| path.last().cloned().unwrap_or_default());
        out.push((name, path));
    }
}

/// The `use` declarations of `code` (flattened) and the code without them.
fn split_uses(code: &str) -> (Vec<(String, Vec<String>)>, String) {
    let bytes = code.as_bytes();
    let mut out = bytes.to_vec();
    let mut imports = Vec::new();
    let mut i = 0;
    while i + 4 <= bytes.len() {
        let boundary = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if boundary && &bytes[i..i + 3] == b"use" && bytes[i + 3].is_ascii_whitespace() {
            let end = code[i..].find(';').map_or(code.len(), |k| i + k);
            let tree = &code[i + 3..end];
            flatten(&tree_tokens(tree), &[], &mut imports);
            // `pub use`/`pub(crate) use`: the visibility goes with the declaration.
            let mut start = i;
            let before = code[..i].trim_end();
            if before.ends_with("pub") {
                start = before.len() - 3;
            } else if before.ends_with(')') {
                if let Some(p) = before.rfind("pub(") {
                    start = p;
                }
            }
            for b in &mut out[start..end.min(bytes.len())] {
                if *b != b'\n' {
                    *b = b' ';
                }
            }
            i = end;
        } else {
            i += 1;
        }
    }
    (imports, String::from_utf8(out).unwrap())
}

/// The identifiers of `code` with their byte offsets.
fn words(code: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, ch) in code.char_indices() {
        let part = ch.is_alphanumeric() || ch == '_';
        match (part, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, &code[s..i]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, &code[s..]));
    }
    out
}

/// The names declared at the top level of `code` (brace depth 0), and the child
/// modules `mod x;`.
fn declarations(code: &str) -> (BTreeSet<String>, BTreeSet<String>) {
    let mut items = BTreeSet::new();
    let mut children = BTreeSet::new();
    let depth_at = {
        let mut d = Vec::with_capacity(code.len());
        let mut depth = 0i32;
        for b in code.bytes() {
            d.push(depth);
            match b {
                b'{' => depth += 1,
                b'}' => depth -= 1,
                _ => {}
            }
        }
        d
    };
    let ws = words(code);
    for k in 0..ws.len() {
        let (at, w) = ws[k];
        if depth_at[at] != 0 {
            continue;
        }
        let Some(&(_, name)) = ws.get(k + 1) else {
            continue;
        };
        match w {
            "fn" | "struct" | "enum" | "trait" | "type" | "const" | "static" | "union" => {
                items.insert(name.to_string());
            }
            "macro_rules" => {
                items.insert(name.to_string());
            }
            "mod" => {
                let after = code[ws[k + 1].0 + name.len()..].trim_start();
                if after.starts_with(';') {
                    children.insert(name.to_string());
                }
            }
            _ => {}
        }
    }
    (items, children)
}

/// The modules of the crate whose root file is `root` (`lib.rs` or `main.rs`).
fn read_crate(root: &Path) -> Vec<Module> {
    let mut modules = Vec::new();
    let mut todo = vec![(Vec::<String>::new(), root.to_path_buf())];
    while let Some((path, file)) = todo.pop() {
        let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{file:?}: {e}"));
        let (code, test_children) = without_tests(&blank(&text));
        let (imports, code) = split_uses(&code);
        let (items, children) = declarations(&code);
        let children: BTreeSet<String> = children.difference(&test_children).cloned().collect();
        let dir = if path.is_empty() || file.file_name().is_some_and(|f| f == "mod.rs") {
            file.parent().unwrap().to_path_buf()
        } else {
            file.with_extension("")
        };
        for c in &children {
            let (flat, nested) = (dir.join(format!("{c}.rs")), dir.join(c).join("mod.rs"));
            let child_file = if flat.exists() { flat } else { nested };
            let mut p = path.clone();
            p.push(c.clone());
            todo.push((p, child_file));
        }
        modules.push(Module {
            path,
            code,
            children,
            items,
            imports,
        });
    }
    modules.sort_by(|a, b| a.path.cmp(&b.path));
    modules
}

/// A crate's modules and the resolution of paths in them.
struct Crate {
    modules: Vec<Module>,
    index: BTreeMap<Vec<String>, usize>,
}

impl Crate {
    fn new(modules: Vec<Module>) -> Crate {
        let index = modules
            .iter()
            .enumerate()
            .map(|(i, m)| (m.path.clone(), i))
            .collect();
        Crate { modules, index }
    }

    fn child(&self, m: usize, name: &str) -> Option<usize> {
        if !self.modules[m].children.contains(name) {
            return None;
        }
        let mut p = self.modules[m].path.clone();
        p.push(name.to_string());
        self.index.get(&p).copied()
    }

    fn parent(&self, m: usize) -> Option<usize> {
        let p = &self.modules[m].path;
        p.split_last()
            .and_then(|(_, up)| self.index.get(up).copied())
    }

    /// Where the first segment of a path written in module `m` starts: the module it
    /// names and the segments after it, or `None` for a path into another crate (or a
    /// local item, which is no dependency).
    fn start<'a>(
        &self,
        m: usize,
        path: &'a [String],
        seen: &mut BTreeSet<(usize, String)>,
    ) -> Option<(usize, &'a [String])> {
        let (first, rest) = path.split_first()?;
        match first.as_str() {
            "crate" => Some((self.index[&Vec::new()], rest)),
            "self" => Some((m, rest)),
            "super" => {
                let mut at = self.parent(m)?;
                let mut rest = rest;
                while rest.first().map(String::as_str) == Some("super") {
                    at = self.parent(at)?;
                    rest = &rest[1..];
                }
                Some((at, rest))
            }
            name => {
                if let Some(c) = self.child(m, name) {
                    return Some((c, rest));
                }
                // A module imported under this name.
                let (_, target) = self.modules[m].imports.iter().find(|(n, _)| n == name)?;
                let target = target.clone();
                if !seen.insert((m, name.to_string())) {
                    return None;
                }
                let (at, tail) = self.start(m, &target, seen)?;
                let at = self.walk_modules(at, tail)?;
                Some((at, rest))
            }
        }
    }

    /// The module that `segments` (all of them module names) lead to from `m`.
    fn walk_modules(&self, m: usize, segments: &[String]) -> Option<usize> {
        let mut at = m;
        for s in segments {
            at = self.child(at, s)?;
        }
        Some(at)
    }

    /// The module that defines what `path`, written in module `m`, names.
    fn resolve(
        &self,
        m: usize,
        path: &[String],
        seen: &mut BTreeSet<(usize, String)>,
    ) -> Option<usize> {
        let (mut at, rest) = self.start(m, path, seen)?;
        for (k, s) in rest.iter().enumerate() {
            if let Some(c) = self.child(at, s) {
                at = c;
                continue;
            }
            let module = &self.modules[at];
            if module.items.contains(s) {
                return Some(at);
            }
            // A re-export (or an import a descendant may reach).
            if let Some((_, target)) = module.imports.iter().find(|(n, _)| n == s) {
                if !seen.insert((at, s.clone())) {
                    return Some(at);
                }
                let mut full = target.clone();
                full.extend_from_slice(&rest[k + 1..]);
                return self.resolve(at, &full, seen).or(Some(at));
            }
            for (_, target) in module.imports.iter().filter(|(n, _)| n == "*") {
                let mut full = target.clone();
                full.extend_from_slice(&rest[k..]);
                if seen.insert((at, format!("*{s}"))) {
                    if let Some(d) = self.resolve(at, &full, seen) {
                        return Some(d);
                    }
                }
            }
            return Some(at);
        }
        Some(at)
    }

    /// The dependencies of each module: the module depended on, with the path that
    /// makes the dependency.
    fn edges(&self) -> Vec<BTreeMap<usize, String>> {
        let mut all = Vec::new();
        for (m, module) in self.modules.iter().enumerate() {
            let mut deps: BTreeMap<usize, String> = BTreeMap::new();
            // The names mentioned as themselves: not a declaration (`mod x;`, `fn x`),
            // a method (`.x`) or a segment after `::` that merely share the name.
            let ws = words(&module.code);
            let mentioned: BTreeSet<&str> = ws
                .iter()
                .enumerate()
                .filter(|(k, (at, _))| {
                    let declared = *k > 0
                        && matches!(ws[k - 1].1, "mod" | "fn")
                        && module.code[ws[k - 1].0 + ws[k - 1].1.len()..*at]
                            .trim()
                            .is_empty();
                    let before = module.code[..*at].trim_end();
                    !(declared || before.ends_with('.') || before.ends_with("::"))
                })
                .map(|(_, (_, w))| *w)
                .collect();
            for (name, path) in &module.imports {
                if name != "*" && name != "_" && !mentioned.contains(name.as_str()) {
                    continue;
                }
                if let Some(d) = self.resolve(m, path, &mut BTreeSet::new()) {
                    deps.entry(d)
                        .or_insert_with(|| format!("use {}", path.join("::")));
                }
            }
            // Paths in the code: a word followed by `::`.
            let ws = words(&module.code);
            let mut k = 0;
            while k < ws.len() {
                let mut path = vec![ws[k].1.to_string()];
                let mut end = ws[k].0 + ws[k].1.len();
                let mut j = k + 1;
                while j < ws.len() && module.code[end..ws[j].0].trim() == "::" {
                    path.push(ws[j].1.to_string());
                    end = ws[j].0 + ws[j].1.len();
                    j += 1;
                }
                let preceded_by_colons = module.code[..ws[k].0].trim_end().ends_with("::");
                if path.len() > 1 && !preceded_by_colons {
                    if let Some(d) = self.resolve(m, &path, &mut BTreeSet::new()) {
                        deps.entry(d).or_insert_with(|| path.join("::"));
                    }
                }
                k = j.max(k + 1);
            }
            deps.remove(&m);
            all.push(deps);
        }
        all
    }

    fn name(&self, m: usize) -> String {
        let p = &self.modules[m].path;
        if p.is_empty() {
            "crate".into()
        } else {
            p.join("::")
        }
    }
}

/// The strongly connected components of more than one module (Tarjan).
fn cycles(edges: &[BTreeMap<usize, String>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        edges: &'a [BTreeMap<usize, String>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for &w in s.edges[v].keys() {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut component = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.out.push(component);
            }
        }
    }
    let n = edges.len();
    let mut s = State {
        edges,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The circles of the crate rooted at `root`, each as its modules and the
/// dependencies among them (with the path that makes each).
fn circles(root: &Path) -> Vec<String> {
    let krate = Crate::new(read_crate(root));
    let edges = krate.edges();
    cycles(&edges)
        .into_iter()
        .map(|component| {
            let members: BTreeSet<usize> = component.iter().copied().collect();
            let mut text = format!(
                "{}:",
                component
                    .iter()
                    .map(|&m| krate.name(m))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            for &m in &component {
                for (d, why) in &edges[m] {
                    if members.contains(d) {
                        text += &format!("\n    {} -> {} ({why})", krate.name(m), krate.name(*d));
                    }
                }
            }
            text
        })
        .collect()
}

fn crate_root(name: &str, file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name)
        .join("src")
        .join(file)
}

#[test]
fn no_crate_has_an_import_circle() {
    let mut report = Vec::new();
    for (name, root) in [
        ("kinodyn-sym", "lib.rs"),
        ("kinodyn-jit", "lib.rs"),
        ("kinodyn", "lib.rs"),
        ("kinodyn-cli", "main.rs"),
        ("kinodyn-py", "lib.rs"),
    ] {
        for c in circles(&crate_root(name, root)) {
            report.push(format!("{name}: {c}"));
        }
    }
    assert!(report.is_empty(), "import circles:\n{}", report.join("\n"));
}

/// The reader finds a circle where there is one, and none where the dependency goes
/// one way only.
#[test]
fn the_reader_sees_a_circle_of_two_files() {
    let dir = std::env::temp_dir().join(format!("module_graph_{}", std::process::id()));
    let src = dir.join("src");
    std::fs::create_dir_all(src.join("a")).unwrap();
    let write = |p: &str, t: &str| std::fs::write(src.join(p), t).unwrap();
    write("lib.rs", "pub mod a;\npub mod b;\npub use a::Alpha;\n");
    write(
        "a/mod.rs",
        "mod inner;\npub use inner::Inner;\npub struct Alpha;\n",
    );
    write(
        "a/inner.rs",
        "//! `crate::b::Beta` in a comment is no use\npub struct Inner(pub crate::b::Beta);\n\
         #[cfg(test)]\nmod tests { use crate::Alpha; }\n",
    );
    write(
        "b.rs",
        "pub struct Beta;\nfn f() -> &'static str { \"crate::a::Alpha\" }\n",
    );
    assert!(
        circles(&src.join("lib.rs")).is_empty(),
        "{:?}",
        circles(&src.join("lib.rs"))
    );
    // b uses a's facade for a type defined in a/inner.rs: inner ↔ b.
    write(
        "b.rs",
        "use crate::a::Inner;\npub struct Beta;\npub fn f(_: Inner) {}\n",
    );
    let found = circles(&src.join("lib.rs"));
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].starts_with("a::inner, b:"), "{found:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
