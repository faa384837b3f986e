//! The layering of the sources, read from the code: every `crate::…` path
//! under `src/` (the `use crate::…` lines, grouped `{…}` ones expanded, and
//! inline paths such as `crate::engine::core::maths::cos(x)`; comments are not
//! read) is resolved to the source file it names, and
//!
//! - an import from a lower layer to a higher one fails, by [`LAYERS`]:
//!   core ← sim/signal/data ← model ← ident ← ga/validation/control/sweep ←
//!   jobs ← page ← ui/CLI (an area may import its own layer's other areas,
//!   never one above it);
//! - an import of a re-export at the engine's or the crate's root fails (it
//!   hides which area is imported);
//! - any import circle fails, between files and between areas.
//!
//! The CLI (`src/bin`) reaches the library as `flexarm::…`; those paths
//! are read the same way. Files whose area is in no row of [`LAYERS`] fail:
//! a new engine folder gets its layer here.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Each area (an engine folder, or a top folder of `src/`) and its layer:
/// an area imports only areas of its own layer or a lower one.
const LAYERS: &[(&str, u8)] = &[
    ("engine/core", 0),
    ("engine/sim", 1),
    ("engine/signal", 1),
    ("engine/data", 1),
    ("engine/model", 2),
    ("engine/ident", 3),
    ("engine/ga", 4),
    ("engine/validation", 4),
    ("engine/control", 4),
    ("engine/sweep", 4),
    ("engine/jobs", 5),
    ("page", 6),
    ("ui", 7),
    ("bin", 7),
];

/// The source files, relative to `src/`, with their text.
fn sources() -> Vec<(String, String)> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<(String, String)>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .expect("readable src folder")
            .map(|e| e.expect("a directory entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, root, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                let rel = p.strip_prefix(root).expect("under src").to_string_lossy();
                let text = std::fs::read_to_string(&p).expect("readable source");
                out.push((rel.replace('\\', "/"), text));
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    walk(&root, &root, &mut out);
    out
}

/// The area of a file (`engine/ident/arx/mod.rs` → `engine/ident`), `None`
/// for the roots (`lib.rs`, `engine/mod.rs`), which only declare modules.
fn area(file: &str) -> Option<String> {
    let parts: Vec<&str> = file.split('/').collect();
    match parts.as_slice() {
        ["lib.rs"] | ["engine", "mod.rs"] => None,
        // The page's entry (mounts the page or serves the worker).
        ["main.rs"] => Some("ui".into()),
        ["engine", leaf] => Some(format!("engine/{}", leaf.trim_end_matches(".rs"))),
        ["engine", folder, ..] => Some(format!("engine/{folder}")),
        [top, ..] => Some(top.trim_end_matches(".rs").to_string()),
        [] => None,
    }
}

/// The code of a file without its comments (`//` to the end of a line,
/// `/* … */`), so a doc link is no import.
fn code(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut block = false;
    for line in text.lines() {
        let mut rest = line;
        let mut kept = String::new();
        loop {
            if block {
                match rest.find("*/") {
                    Some(i) => {
                        rest = &rest[i + 2..];
                        block = false;
                    }
                    None => break,
                }
            } else {
                let line_c = rest.find("//");
                let block_c = rest.find("/*");
                match (line_c, block_c) {
                    (Some(l), b) if b.is_none_or(|b| l < b) => {
                        kept.push_str(&rest[..l]);
                        break;
                    }
                    (_, Some(b)) => {
                        kept.push_str(&rest[..b]);
                        rest = &rest[b + 2..];
                        block = true;
                    }
                    _ => {
                        kept.push_str(rest);
                        break;
                    }
                }
            }
        }
        out.push_str(&kept);
        out.push('\n');
    }
    out
}

/// Expands one use tree (`a::{b, c::{d, e}}`) into its paths.
fn expand(tree: &str) -> Vec<String> {
    // `x as y` keeps `x`: the rename is cut before the spaces go.
    let words: Vec<&str> = tree.split_whitespace().collect();
    let tree = words.join(" ").replace(" as ", "@");
    let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
    let Some(open) = tree.find('{') else {
        return vec![tree];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.len().saturating_sub(1)];
    let mut items = Vec::new();
    let (mut depth, mut start) = (0, 0);
    for (i, ch) in inner.char_indices() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&inner[start..]);
    items
        .into_iter()
        .filter(|s| !s.is_empty())
        .flat_map(|s| expand(s).into_iter().map(move |p| format!("{prefix}{p}")))
        .collect()
}

/// Every path of the crate a file's code names, as segments after the
/// root (`crate` in the library, `flexarm` from the CLI), with the root
/// it was reached through.
fn crate_paths(code: &str, roots: &[&str]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    // `use` statements, braces expanded.
    let mut rest = code;
    while let Some(i) = rest.find("use ") {
        let before = rest[..i].chars().next_back();
        rest = &rest[i + 4..];
        if before.is_some_and(ident) {
            continue;
        }
        let Some(end) = rest.find(';') else { break };
        let tree = rest[..end].trim();
        for p in expand(tree) {
            let p = p.trim_start_matches("::");
            let p = p.split('@').next().unwrap_or(p);
            let p = p.strip_suffix("::self").unwrap_or(p);
            let mut segs = p.split("::");
            if segs.next().is_some_and(|r| roots.contains(&r)) {
                out.push(segs.map(String::from).collect());
            }
        }
    }
    // Inline paths: `crate::a::b::c(…)`, `flexarm::engine::…`.
    for root in roots {
        let pat = format!("{root}::");
        let mut rest = code;
        while let Some(i) = rest.find(&pat) {
            let before = rest[..i].chars().next_back();
            let tail = &rest[i + pat.len()..];
            rest = tail;
            if before.is_some_and(|c| ident(c) || c == ':') {
                continue;
            }
            let mut segs = Vec::new();
            let mut t = tail;
            loop {
                let n = t.find(|c: char| !ident(c)).unwrap_or(t.len());
                if n == 0 {
                    break;
                }
                segs.push(t[..n].to_string());
                t = &t[n..];
                match t.strip_prefix("::") {
                    Some(r) if r.starts_with(ident) => t = r,
                    _ => break,
                }
            }
            // A grouped `use` (`crate::a::{…}`) is read above, expanded.
            if !segs.is_empty() && !t.starts_with("::{") {
                out.push(segs);
            }
        }
    }
    out
}

/// The file a path names: the longest prefix of its segments that is a
/// module file (`a/b.rs` or `a/b/mod.rs`) under `base`, or the root file.
fn resolve(files: &BTreeSet<String>, base: &str, root_file: &str, segs: &[String]) -> String {
    for n in (1..=segs.len()).rev() {
        let dir = segs[..n].join("/");
        for cand in [format!("{base}{dir}.rs"), format!("{base}{dir}/mod.rs")] {
            if files.contains(&cand) {
                return cand;
            }
        }
    }
    root_file.to_string()
}

/// The strongly connected components with more than one node (Tarjan).
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct State<'a> {
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        next: usize,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a str) {
        s.index.insert(v, s.next);
        s.low.insert(v, s.next);
        s.next += 1;
        s.stack.push(v);
        s.on_stack.insert(v);
        let graph = s.graph;
        for w in graph.get(v).into_iter().flatten() {
            let w = w.as_str();
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut scc = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                scc.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if scc.len() > 1 {
                scc.sort();
                s.out.push(scc);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The problems of the tree: one line each.
fn problems() -> Vec<String> {
    let layer = |a: &str| LAYERS.iter().find(|(n, _)| *n == a).map(|r| r.1);
    let sources = sources();
    let files: BTreeSet<String> = sources.iter().map(|(f, _)| f.clone()).collect();
    let mut problems = Vec::new();
    let mut file_graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut area_graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (file, text) in &sources {
        let Some(from) = area(file) else { continue };
        let Some(from_layer) = layer(&from) else {
            problems.push(format!("{file}: area {from} has no layer in LAYERS"));
            continue;
        };
        let code = code(text);
        // The CLI names its own modules `crate::…` and the library `flexarm::…`.
        let mut targets = Vec::new();
        if let Some(bin) = file.strip_prefix("bin/") {
            let base = format!("bin/{}/", bin.split('/').next().unwrap_or(""));
            let root = format!("{base}main.rs");
            for segs in crate_paths(&code, &["crate"]) {
                targets.push((resolve(&files, &base, &root, &segs), segs));
            }
            for segs in crate_paths(&code, &["flexarm"]) {
                targets.push((resolve(&files, "", "lib.rs", &segs), segs));
            }
        } else {
            for segs in crate_paths(&code, &["crate"]) {
                targets.push((resolve(&files, "", "lib.rs", &segs), segs));
            }
        }
        for (target, segs) in targets {
            if &target == file {
                continue;
            }
            let path = segs.join("::");
            let Some(to) = area(&target) else {
                problems.push(format!(
                    "{file}: `{path}` goes through a re-export of {target}: name the module"
                ));
                continue;
            };
            file_graph
                .entry(file.clone())
                .or_default()
                .insert(target.clone());
            let Some(to_layer) = layer(&to) else {
                problems.push(format!(
                    "{file}: `{path}`: area {to} has no layer in LAYERS"
                ));
                continue;
            };
            if to_layer > from_layer {
                problems.push(format!(
                    "{file} ({from}, layer {from_layer}) imports `{path}` ({to}, layer {to_layer})"
                ));
            }
            if to != from {
                area_graph.entry(from.clone()).or_default().insert(to);
            }
        }
    }
    for c in circles(&area_graph) {
        problems.push(format!("import circle between areas: {}", c.join(" ↔ ")));
    }
    for c in circles(&file_graph) {
        problems.push(format!("import circle between files: {}", c.join(" ↔ ")));
    }
    problems
}

#[test]
fn imports_follow_the_layers_without_circles() {
    let problems = problems();
    assert!(
        problems.is_empty(),
        "{} layering problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// The reader and the checks themselves, on made-up sources.
#[test]
fn the_reader_finds_grouped_inline_and_renamed_paths() {
    let text = "use crate::engine::{core::lsq, ident::arx::{self, ArxModel, fit_least_squares as fit}};\n\
                // use crate::engine::ga::Ga; a comment\n\
                fn f() { crate::engine::core::maths::cos(1.0); }\n";
    let paths: Vec<String> = crate_paths(&code(text), &["crate"])
        .into_iter()
        .map(|s| s.join("::"))
        .collect();
    assert_eq!(
        paths,
        [
            "engine::core::lsq",
            "engine::ident::arx",
            "engine::ident::arx::ArxModel",
            "engine::ident::arx::fit_least_squares",
            "engine::core::maths::cos",
        ]
    );
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")] {
        g.entry(a.into()).or_default().insert(b.into());
    }
    assert_eq!(circles(&g), [vec!["a", "b", "c"]]);
    let files: BTreeSet<String> = ["engine/ident/arx/mod.rs", "engine/ident/mod.rs"]
        .into_iter()
        .map(String::from)
        .collect();
    let segs: Vec<String> = ["engine", "ident", "arx", "ArxModel"]
        .into_iter()
        .map(String::from)
        .collect();
    assert_eq!(
        resolve(&files, "", "lib.rs", &segs),
        "engine/ident/arx/mod.rs"
    );
    assert_eq!(
        area("engine/ident/arx/mod.rs").as_deref(),
        Some("engine/ident")
    );
    assert_eq!(area("engine/mod.rs"), None);
}
