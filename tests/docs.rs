//! Every code block of the user docs runs somewhere (issue #32): each `docs/*.md` (and the
//! README) with a Rust block is compiled and run as a doc test by `src/lib.rs`, no Rust
//! block is skipped (`ignore`), and Python blocks are run by `python/tests/test_docs.py`.

use std::path::Path;

fn fences(text: &str) -> Vec<&str> {
    text.lines()
        .filter_map(|l| l.trim_start().strip_prefix("```"))
        .filter(|info| !info.trim().is_empty())
        .collect()
}

#[test]
fn every_rust_block_of_the_docs_is_a_doc_test() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib = std::fs::read_to_string(root.join("src/lib.rs")).unwrap();
    let mut files: Vec<_> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    files.push(root.join("README.md"));
    let mut checked = 0;
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let name = path.strip_prefix(root).unwrap().display().to_string();
        let rust: Vec<&str> = fences(&text).into_iter().filter(|f| f.starts_with("rust")).collect();
        if rust.is_empty() {
            continue;
        }
        checked += 1;
        assert!(
            lib.contains(&format!("include_str!(\"../{name}\")")),
            "{name} has Rust blocks that no doc test includes"
        );
        for info in rust {
            assert!(!info.contains("ignore"), "{name}: a ```{info} block is not compiled");
        }
    }
    assert!(checked >= 4, "the README and the three guides with Rust blocks");
}

#[test]
fn the_only_other_blocks_are_commands_and_printed_output() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for entry in std::fs::read_dir(root.join("docs")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "md") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        for info in fences(&text) {
            let language = info.split(',').next().unwrap_or("").trim();
            assert!(
                matches!(language, "rust" | "python" | "sh" | "text"),
                "{}: a ```{info} block no test runs",
                path.display()
            );
        }
    }
}
