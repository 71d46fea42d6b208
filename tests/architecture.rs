//! The crate's layering, checked from its sources: data flows one way, so among the children
//! of any module (the crate's top-level modules, `spline`'s files, ...) the "uses" relation
//! has no cycle, and `unsafe` appears only in the speed module `src/kernels/`.
//!
//! A module uses a sibling when any file in its subtree names a path into the sibling's
//! subtree (`use crate::io::...`, `super::lanes::...`, an inline `crate::bake::f()`).
//! References to an ancestor's own items (`super::Curve` defined in `spline/mod.rs`) are the
//! usual Rust facade and are not edges. Test code (after a file's `#[cfg(test)]`, and
//! `tests.rs` / `test_support.rs` files) is left out: tests may reach anywhere.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path below the crate root, e.g. `["spline", "lanes"]`.
type ModPath = Vec<String>;

/// Every `.rs` file under `src/` (the binary's `main.rs` and `cli/` excluded: it is a
/// separate crate on top of the library), with its module path and non-test text.
fn sources() -> Vec<(ModPath, PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src is readable") {
            let path = entry.expect("dir entry").path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let rel = path.strip_prefix(&root).expect("under src");
            let mut parts: Vec<String> = rel
                .iter()
                .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
                .collect();
            let name = parts.last().cloned().unwrap_or_default();
            if parts[0] == "main" || parts[0] == "cli" {
                continue;
            }
            if name == "tests" || name == "test_support" {
                continue;
            }
            if name == "mod" || name == "lib" {
                parts.pop();
            }
            let text = std::fs::read_to_string(&path).expect("source is readable");
            let code = match text.find("#[cfg(test)]") {
                Some(cut) => text[..cut].to_string(),
                None => text,
            };
            out.push((parts, path, strip_comments(&code)));
        }
    }
    out.sort();
    out
}

/// The text without `//` comments (doc comments included) and string literals' contents.
fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let mut in_str = false;
        let mut prev = ' ';
        let mut kept = String::new();
        let chars: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            let c = chars[i];
            if !in_str && c == '/' && chars.get(i + 1) == Some(&'/') {
                break;
            }
            if c == '"' && prev != '\\' && prev != '\'' {
                in_str = !in_str;
                kept.push('"');
            } else if !in_str {
                kept.push(c);
            }
            prev = if prev == '\\' && c == '\\' { ' ' } else { c };
            i += 1;
        }
        out.push_str(&kept);
        out.push('\n');
    }
    out
}

/// Expands a `use` tree (`crate::{a::b, c::{d, e}}`) into its paths.
fn expand(tree: &str) -> Vec<String> {
    let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
    let Some(open) = tree.find('{') else {
        return vec![tree];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0usize, 0usize);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth = depth.saturating_sub(1),
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[start..]);
    parts
        .into_iter()
        .filter(|p| !p.is_empty())
        .flat_map(|p| expand(p).into_iter().map(move |q| format!("{prefix}{q}")))
        .collect()
}

/// Every path a file names from `crate`, `super` or `self`, resolved to segments below the
/// crate root.
fn references(module: &ModPath, code: &str) -> Vec<ModPath> {
    let mut paths = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("use ") {
        let before = rest[..at].chars().last();
        let tail = &rest[at + 4..];
        let end = tail.find(';').unwrap_or(tail.len());
        if before.is_none_or(|c| !c.is_alphanumeric() && c != '_') {
            paths.extend(expand(&tail[..end]));
        }
        rest = &tail[end..];
    }
    for (i, _) in code.match_indices("::") {
        let start = code[..i]
            .rfind(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .map_or(0, |s| s + 1);
        let end = code[i..]
            .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .map_or(code.len(), |e| i + e);
        let path = &code[start..end];
        if path.starts_with("crate::") || path.starts_with("super::") || path.starts_with("self::")
        {
            paths.push(path.to_string());
        }
    }
    paths
        .into_iter()
        .filter_map(|p| {
            let segs: Vec<&str> = p.split("::").filter(|s| !s.is_empty()).collect();
            let mut base: ModPath;
            let mut i = 0;
            match segs.first() {
                Some(&"crate") => {
                    base = Vec::new();
                    i = 1;
                }
                Some(&"super") | Some(&"self") => {
                    base = module.clone();
                    while let Some(&s) = segs.get(i) {
                        match s {
                            "super" => {
                                base.pop()?;
                            }
                            "self" => {}
                            _ => break,
                        }
                        i += 1;
                    }
                }
                _ => return None,
            }
            base.extend(segs[i..].iter().map(|s| s.to_string()));
            Some(base)
        })
        .fold(Vec::new(), |mut seen, p| {
            if !seen.contains(&p) {
                seen.push(p);
            }
            seen
        })
}

/// The edges between sibling modules: `(parent, from child, to child)`.
fn sibling_edges() -> BTreeSet<(ModPath, String, String)> {
    let files = sources();
    let modules: BTreeSet<ModPath> = files.iter().map(|(m, _, _)| m.clone()).collect();
    let mut edges = BTreeSet::new();
    for (module, _, code) in &files {
        for target in references(module, code) {
            // The longest prefix of the path that is a module of the crate.
            let target: ModPath = (0..=target.len())
                .rev()
                .map(|n| target[..n].to_vec())
                .find(|p| modules.contains(p))
                .unwrap_or_default();
            // The common ancestor, then the two children of it on either side.
            let common = module
                .iter()
                .zip(&target)
                .take_while(|(a, b)| a == b)
                .count();
            if common < module.len() && common < target.len() {
                edges.insert((
                    module[..common].to_vec(),
                    module[common].clone(),
                    target[common].clone(),
                ));
            }
        }
    }
    edges
}

/// The cycles of a graph, one per strongly connected component of two or more nodes.
fn cycles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    let nodes: BTreeSet<&String> = edges
        .iter()
        .flat_map(|(a, bs)| std::iter::once(a).chain(bs))
        .collect();
    let reach = |from: &String| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(n) = stack.pop() {
            for m in edges.get(&n).into_iter().flatten() {
                if seen.insert(m.clone()) {
                    stack.push(m.clone());
                }
            }
        }
        seen
    };
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for n in nodes {
        if done.contains(n) {
            continue;
        }
        let from_n = reach(n);
        if !from_n.contains(n) {
            continue;
        }
        let comp: Vec<String> = from_n
            .iter()
            .filter(|m| reach(m).contains(n))
            .cloned()
            .collect();
        done.extend(comp.iter().cloned());
        out.push(comp);
    }
    out
}

#[test]
fn no_module_uses_a_sibling_that_uses_it_back() {
    let mut by_parent: BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for (parent, from, to) in sibling_edges() {
        by_parent
            .entry(parent)
            .or_default()
            .entry(from)
            .or_default()
            .insert(to);
    }
    assert!(
        by_parent.get(&Vec::new()).is_some_and(|g| g.len() > 3),
        "the checker found too few top-level edges to be reading the sources: {by_parent:?}"
    );
    let mut found = Vec::new();
    for (parent, graph) in &by_parent {
        for cycle in cycles(graph) {
            let at = if parent.is_empty() {
                "crate".to_string()
            } else {
                format!("crate::{}", parent.join("::"))
            };
            let detail: Vec<String> = cycle
                .iter()
                .map(|n| {
                    let uses: Vec<&String> = graph
                        .get(n)
                        .into_iter()
                        .flatten()
                        .filter(|m| cycle.contains(m))
                        .collect();
                    format!("{n} -> {uses:?}")
                })
                .collect();
            found.push(format!("in {at}: {}", detail.join(", ")));
        }
    }
    assert!(found.is_empty(), "import cycles:\n{}", found.join("\n"));
}

#[test]
fn unsafe_lives_only_in_the_kernels_module() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut stack = vec![root.clone()];
    let mut found = Vec::new();
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src is readable") {
            let path = entry.expect("dir entry").path();
            if path.is_dir() {
                if path != root.join("kernels") {
                    stack.push(path);
                }
                continue;
            }
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let text = strip_comments(&std::fs::read_to_string(&path).expect("readable"));
            for (n, line) in text.lines().enumerate() {
                let words = line.split(|c: char| !(c.is_alphanumeric() || c == '_'));
                if words.into_iter().any(|w| w == "unsafe") && !line.contains("unsafe_code") {
                    found.push(format!("{}:{}: {}", path.display(), n + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "unsafe outside src/kernels/:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_checker_sees_a_cycle_and_a_use_tree() {
    assert_eq!(
        expand("crate::{a::b, c::{d, e}}"),
        vec!["crate::a::b", "crate::c::d", "crate::c::e"]
    );
    let module: ModPath = vec!["spline".into(), "lanes".into()];
    assert_eq!(
        references(
            &module,
            "use super::super::io::x;\nlet y = crate::bake::f();"
        ),
        vec![
            vec!["io".to_string(), "x".to_string()],
            vec!["bake".to_string(), "f".to_string()]
        ]
    );
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("c".into());
    g.entry("c".into()).or_default().insert("a".into());
    g.entry("c".into()).or_default().insert("d".into());
    assert_eq!(
        cycles(&g),
        vec![vec!["a".to_string(), "b".into(), "c".into()]]
    );
}
