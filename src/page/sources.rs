//! A test over the page's sources: no kept-settings key is written in
//! `src/ui/` (a literal `"nn.max_fail"`, `format!("sweep.{key}")`,
//! `format!("{section}.data.input")`): the view binds its fields to the
//! rows of `page`'s tables, which declare each key once. (A kept default
//! cannot be written there either: the binding functions of
//! `ui::components::fields` make the field's value from the row.)

use std::path::Path;

/// Every section a kept key starts with, and the data chooser's part.
const SECTIONS: [&str; 8] = [
    "nn",
    "ga",
    "control",
    "sweep",
    "data",
    "simulation",
    "results",
    "validation",
];

/// The kept keys written in `source`, as `(line, text)`.
fn literal_keys(source: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (i, line) in source.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        for section in SECTIONS {
            // A literal that starts with a section (`"nn.`), or a key
            // built after a section's name (`{section}.data.`).
            for needle in [format!("\"{section}."), format!("}}.{section}.")] {
                if code.contains(&needle) {
                    found.push((i + 1, line.trim().to_string()));
                }
            }
        }
    }
    found
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src/ui is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn the_view_writes_no_kept_key() {
    let ui = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/ui");
    let mut files = Vec::new();
    rust_files(&ui, &mut files);
    assert!(files.len() > 10, "the page's files are found");
    let mut found = Vec::new();
    for file in files {
        let source = std::fs::read_to_string(&file).expect("a source file");
        for (line, text) in literal_keys(&source) {
            found.push(format!("{}:{line}: {text}", file.display()));
        }
    }
    assert!(
        found.is_empty(),
        "kept keys written in src/ui:\n{}",
        found.join("\n")
    );
}

/// The check finds the forms the view used to write.
#[test]
fn the_check_finds_a_written_key() {
    for line in [
        r#"let max_fail = mlp("max-fail").kept(state, "nn.max_fail");"#,
        r#"keep_choice(state, format!("nn.activation{}", i + 1), a);"#,
        r#"keep_text(state, format!("sweep.{key}"), t);"#,
        r#"keep_choice(state, format!("{section}.data.input"), self.input);"#,
        r#"m.insert("nn.ny".into(), k.to_string());"#,
        r#"keep_choice(state, "results.3d.azimuth", azimuth);"#,
    ] {
        assert_eq!(literal_keys(line).len(), 1, "{line}");
    }
    assert!(literal_keys(r#"// kept as "nn.max_fail""#).is_empty());
    assert!(literal_keys(r#"field_of(epochs, "epochs")"#).is_empty());
}
