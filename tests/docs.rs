//! The crate's docs and sources keep their rules. Every code block of the user docs runs
//! somewhere (issue #32): each `docs/*.md` (and the README) with a Rust block is compiled
//! and run as a doc test by `src/lib.rs`, no Rust block is skipped (`ignore`), and Python
//! blocks are run by `python/tests/test_docs.py`. And no file of `src/` imports one that
//! imports it back (issue #34; `docs/architecture.md`, "Layout").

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

// ---------------------------------------------------------------------------
// The crate's import graph (#34): no file imports, through any chain of
// `use crate::…`, `use super::…` or inline `crate::…` paths, a file that
// imports it back.
// ---------------------------------------------------------------------------

use std::collections::{BTreeMap, BTreeSet, HashMap};

/// Each module of `src/` ("" for lib.rs, "io::c3d" for src/io/c3d.rs) and its code: comments
/// and the trailing `#[cfg(test)] mod tests` dropped (a test may reach anywhere).
fn sources(root: &Path) -> BTreeMap<String, String> {
    fn walk(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let src = root.join("src");
    let mut files = Vec::new();
    walk(&src, &mut files);
    files
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(&src).unwrap().with_extension("");
            let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
            if parts.last().is_some_and(|l| l == "mod" || l == "lib") {
                parts.pop();
            }
            let text = std::fs::read_to_string(&p).unwrap();
            let text = text.split("#[cfg(test)]\nmod tests").next().unwrap_or("");
            let code: String =
                text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
            (parts.join("::"), code)
        })
        .collect()
}

/// The identifier at the start of `s`.
fn ident(s: &str) -> &str {
    let end = s.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(s.len());
    &s[..end]
}

/// The paths of a `use` tree (`a::{b, c::{d as e}}` → `a::b`, `a::c::d`).
fn use_paths(tree: &str, prefix: &str, out: &mut Vec<String>) {
    let tree = tree.trim();
    if let Some(open) = tree.find('{') {
        let head = tree[..open].trim_end_matches("::").trim();
        let prefix = if head.is_empty() { prefix.to_owned() } else { format!("{prefix}{head}::") };
        let body = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let (mut depth, mut start) = (0, 0);
        for (i, c) in body.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    use_paths(&body[start..i], &prefix, out);
                    start = i + 1;
                }
                _ => {}
            }
        }
        use_paths(&body[start..], &prefix, out);
    } else if !tree.is_empty() {
        let path = tree.split(" as ").next().unwrap_or("").trim();
        out.push(format!("{prefix}{path}"));
    }
}

struct Crate {
    modules: BTreeMap<String, String>,
    /// Per module: the names it defines (→ itself) or declares as child modules (→ the child).
    defines: HashMap<String, HashMap<String, String>>,
    /// Per module: the names it re-exports (`pub use`), as the path they come from.
    exports: HashMap<String, HashMap<String, String>>,
}

impl Crate {
    fn read(root: &Path) -> Self {
        let modules = sources(root);
        let mut defines: HashMap<String, HashMap<String, String>> = HashMap::new();
        let mut exports: HashMap<String, HashMap<String, String>> = HashMap::new();
        for (m, code) in &modules {
            let d = defines.entry(m.clone()).or_default();
            for word in ["fn ", "struct ", "enum ", "trait ", "const ", "type ", "static ", "macro_rules! "] {
                for (at, _) in code.match_indices(word) {
                    let before = code[..at].chars().next_back().unwrap_or(' ');
                    if before.is_alphanumeric() || before == '_' {
                        continue;
                    }
                    let name = ident(&code[at + word.len()..]);
                    if !name.is_empty() {
                        d.insert(name.to_owned(), m.clone());
                    }
                }
            }
            for (at, _) in code.match_indices("mod ") {
                let rest = &code[at + 4..];
                let name = ident(rest);
                if !name.is_empty() && rest[name.len()..].trim_start().starts_with(';') {
                    let child = if m.is_empty() { name.to_owned() } else { format!("{m}::{name}") };
                    d.insert(name.to_owned(), child);
                }
            }
            for (at, _) in code.match_indices("use ") {
                let head = code[..at].trim_end();
                if !(head.ends_with("pub") || head.ends_with("pub(crate)") || head.ends_with("pub(super)")) {
                    continue;
                }
                let end = code[at..].find(';').map_or(code.len(), |e| at + e);
                let mut paths = Vec::new();
                use_paths(&code[at + 4..end], "", &mut paths);
                for p in paths {
                    let name = p.rsplit("::").next().unwrap_or("").to_owned();
                    exports.entry(m.clone()).or_default().insert(name, p);
                }
            }
        }
        Self { modules, defines, exports }
    }

    /// The module `path`, written in module `here`, starts from, and its remaining segments.
    fn start<'p>(&self, path: &'p str, here: &str) -> (String, Vec<&'p str>) {
        let mut segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
        let mut module = here.to_owned();
        match segments.first() {
            Some(&"crate") => {
                module.clear();
                segments.remove(0);
            }
            Some(&"self") => {
                segments.remove(0);
            }
            _ => {}
        }
        while segments.first() == Some(&"super") {
            segments.remove(0);
            module = module.rsplit_once("::").map_or(String::new(), |(p, _)| p.to_owned());
        }
        (module, segments)
    }

    /// The file that defines what `path` (written in `here`) names.
    fn resolve(&self, path: &str, here: &str, depth: usize) -> Option<String> {
        let (mut module, segments) = self.start(path, here);
        for s in segments {
            let child = if module.is_empty() { s.to_owned() } else { format!("{module}::{s}") };
            if self.modules.contains_key(&child) {
                module = child;
                continue;
            }
            if let Some(m) = self.defines.get(&module).and_then(|d| d.get(s)) {
                return Some(m.clone());
            }
            if let Some(p) = self.exports.get(&module).and_then(|e| e.get(s))
                && depth < 16
                && !p.ends_with('*')
            {
                return self.resolve(p, &module, depth + 1);
            }
            return Some(module);
        }
        Some(module)
    }

    /// Module → the modules it imports, with the paths that tie them.
    fn imports(&self) -> BTreeMap<String, BTreeMap<String, BTreeSet<String>>> {
        let mut graph: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
        for (m, code) in &self.modules {
            let mut paths = Vec::new();
            for (at, _) in code.match_indices("use ") {
                let before = code[..at].chars().next_back().unwrap_or(' ');
                if before.is_alphanumeric() || before == '_' {
                    continue;
                }
                let end = code[at..].find(';').map_or(code.len(), |e| at + e);
                let tree = code[at + 4..end].trim();
                if tree.starts_with("crate::") || tree.starts_with("super::") || tree.starts_with("self::") {
                    use_paths(tree, "", &mut paths);
                }
            }
            for start in ["crate::", "super::"] {
                for (at, _) in code.match_indices(start) {
                    let before = code[..at].chars().next_back().unwrap_or(' ');
                    if before.is_alphanumeric() || before == '_' || before == ':' {
                        continue;
                    }
                    let rest = &code[at..];
                    let end = rest
                        .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                        .unwrap_or(rest.len());
                    paths.push(rest[..end].trim_end_matches(':').to_owned());
                }
            }
            // (`super::*` is an inline module's view of its own file.)
            for p in paths.into_iter().filter(|p| p != "super::*") {
                if let Some(target) = self.resolve(&p, m, 0)
                    && &target != m
                    && !target.is_empty()
                    // (A module's parent declares it; only a use of the parent's own items is an import.)
                    && self.modules.contains_key(&target)
                {
                    graph.entry(m.clone()).or_default().entry(target).or_default().insert(p);
                }
            }
        }
        graph
    }
}

/// The strongly connected components of more than one module (Tarjan).
fn cycles(graph: &BTreeMap<String, BTreeMap<String, BTreeSet<String>>>) -> Vec<Vec<String>> {
    struct State<'g> {
        graph: &'g BTreeMap<String, BTreeMap<String, BTreeSet<String>>>,
        index: HashMap<&'g str, usize>,
        low: HashMap<&'g str, usize>,
        stack: Vec<&'g str>,
        on_stack: BTreeSet<&'g str>,
        found: Vec<Vec<String>>,
    }
    fn visit<'g>(s: &mut State<'g>, v: &'g str) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on_stack.insert(v);
        if let Some(edges) = s.graph.get(v) {
            for w in edges.keys() {
                let w = w.as_str();
                if !s.index.contains_key(w) {
                    visit(s, w);
                    let low = s.low[v].min(s.low[w]);
                    s.low.insert(v, low);
                } else if s.on_stack.contains(w) {
                    let low = s.low[v].min(s.index[w]);
                    s.low.insert(v, low);
                }
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w.to_owned());
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.found.push(component);
            }
        }
    }
    let mut s = State {
        graph,
        index: HashMap::new(),
        low: HashMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        found: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.found
}

#[test]
fn no_file_of_the_crate_imports_one_that_imports_it_back() {
    let krate = Crate::read(Path::new(env!("CARGO_MANIFEST_DIR")));
    let graph = krate.imports();
    // The reader sees the crate: the models import the validators, the readers the models.
    assert!(graph["muscle::parameters"].contains_key("series"), "{:?}", graph.get("muscle::parameters"));
    assert!(graph["io::osim"].keys().any(|k| k.starts_with("musculotendon")));
    let mut report = String::new();
    for component in cycles(&graph) {
        report.push_str(&format!("a cycle of {} files:\n", component.len()));
        for a in &component {
            for (b, paths) in &graph[a] {
                if component.contains(b) {
                    let shown: Vec<&str> = paths.iter().map(String::as_str).take(3).collect();
                    report.push_str(&format!("  {a} imports {b}: {}\n", shown.join(", ")));
                }
            }
        }
    }
    assert!(report.is_empty(), "{report}");
}

/// The check finds what it is for: a cycle through a re-export and a `super::` path, on a
/// crate written for it.
#[test]
fn the_import_check_finds_a_cycle_through_a_re_export() {
    let root = std::env::temp_dir().join(format!("musculotendon_cycle_{}", std::process::id()));
    let src = root.join("src");
    std::fs::create_dir_all(src.join("models")).unwrap();
    let files = [
        ("lib.rs", "pub mod limits;\npub mod models;\n"),
        (
            "limits.rs",
            "// crate::models::Unit in a comment is no import\npub const MAX: f64 = crate::models::DEFAULT;\n",
        ),
        ("models/mod.rs", "mod unit;\npub use unit::{DEFAULT, Unit};\n"),
        (
            "models/unit.rs",
            "use crate::limits::MAX;\npub const DEFAULT: f64 = 1.0;\npub struct Unit;\n#[cfg(test)]\nmod tests { use super::super::*; }\n",
        ),
    ];
    for (name, text) in files {
        std::fs::write(src.join(name), text).unwrap();
    }
    let krate = Crate::read(&root);
    let graph = krate.imports();
    assert!(graph["limits"].contains_key("models::unit"), "{graph:?}");
    assert_eq!(cycles(&graph), vec![vec!["limits".to_owned(), "models::unit".to_owned()]]);
    std::fs::remove_dir_all(&root).unwrap();
}
