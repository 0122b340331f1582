//! No module import cycles in the master crates: each crate's `src` is scanned for `crate::`,
//! `super::` and `self::` paths (grouped `use` trees included; comments and `#[cfg(test)]`
//! modules left out), the module graph is built and every strongly connected component of more
//! than one module is reported as a cycle. Edges between a module and its own ancestors or
//! descendants are containment, not layering, and are not counted. Cycles between crates cannot
//! exist (cargo refuses them).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The master crates, relative to the workspace root.
const MASTER_CRATES: [&str; 5] = ["master/core", "master/fmi", "master/ssp", "master/study", "master"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// Module path (`a::b`; the crate root is empty) of each `.rs` file under `src`.
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    fn walk(dir: &Path, src: &Path, out: &mut BTreeMap<Vec<String>, PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, src, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                let rel = p.strip_prefix(src).unwrap().with_extension("");
                let mut path: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
                if matches!(path.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                    path.pop();
                }
                out.insert(path, p);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, src, &mut out);
    out
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Ident(String),
    PathSep,
    Open,
    Close,
    Comma,
    Other,
}

/// The code of a file without what follows `#[cfg(test)]` (test modules come last).
fn code(text: &str) -> String {
    text.split("#[cfg(test)]").next().unwrap_or("").to_string()
}

fn tokens(code: &str) -> Vec<Token> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch.is_alphanumeric() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Token::Ident(c[start..i].iter().collect()));
            continue;
        }
        // Comments, string and character literals are skipped (paths in them are not references).
        if ch == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
            continue;
        }
        if ch == '/' && c.get(i + 1) == Some(&'*') {
            i += 2;
            while i + 1 < c.len() && !(c[i] == '*' && c[i + 1] == '/') {
                i += 1;
            }
            i += 2;
            continue;
        }
        if ch == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(Token::Other);
            continue;
        }
        if ch == '\'' && (c.get(i + 2) == Some(&'\'') || c.get(i + 1) == Some(&'\\')) {
            // A character literal (`'"'`, `'\n'`, `'\''`), not a lifetime.
            i += if c.get(i + 1) == Some(&'\\') { 3 } else { 2 };
            while i < c.len() && c[i] != '\'' {
                i += 1;
            }
            i += 1;
            out.push(Token::Other);
            continue;
        }
        out.push(match ch {
            ':' if c.get(i + 1) == Some(&':') => {
                i += 1;
                Token::PathSep
            }
            '{' => Token::Open,
            '}' => Token::Close,
            ',' => Token::Comma,
            c if c.is_whitespace() => {
                i += 1;
                continue;
            }
            _ => Token::Other,
        });
        i += 1;
    }
    out
}

/// Parses a path tree at `t[*i]` (`a::b`, `a::{b, c::d}`, `a::*`), appending every full path.
fn path_tree(t: &[Token], i: &mut usize, prefix: &[String], out: &mut Vec<Vec<String>>) {
    let mut path = prefix.to_vec();
    loop {
        match t.get(*i) {
            Some(Token::Ident(s)) => {
                path.push(s.clone());
                *i += 1;
            }
            Some(Token::Open) => {
                *i += 1;
                while *i < t.len() && t[*i] != Token::Close {
                    if t[*i] == Token::Comma {
                        *i += 1;
                        continue;
                    }
                    let before = *i;
                    path_tree(t, i, &path, out);
                    if *i == before {
                        *i += 1;
                    }
                }
                *i += 1;
                return;
            }
            _ => break,
        }
        if t.get(*i) == Some(&Token::PathSep) {
            *i += 1;
        } else {
            break;
        }
    }
    out.push(path);
}

/// The modules module `me` of `all` refers to (other than itself, its ancestors and descendants).
fn references(me: &[String], code: &str, all: &BTreeSet<Vec<String>>) -> BTreeSet<Vec<String>> {
    let t = tokens(code);
    let mut paths = Vec::new();
    let mut i = 0;
    while i + 1 < t.len() {
        let preceded_by_path = i > 0 && t[i - 1] == Token::PathSep;
        if t[i + 1] != Token::PathSep || preceded_by_path {
            i += 1;
            continue;
        }
        let base = match &t[i] {
            Token::Ident(s) if s == "crate" => Some(Vec::new()),
            Token::Ident(s) if s == "super" || s == "self" => {
                let mut base = me.to_vec();
                let mut j = i;
                while let (Some(Token::Ident(s)), Some(Token::PathSep)) = (t.get(j), t.get(j + 1)) {
                    match s.as_str() {
                        "super" => {
                            base.pop();
                        }
                        "self" => {}
                        _ => break,
                    }
                    j += 2;
                }
                i = j - 2;
                Some(base)
            }
            _ => None,
        };
        match base {
            Some(base) => {
                i += 2;
                path_tree(&t, &mut i, &base, &mut paths);
            }
            None => i += 1,
        }
    }
    let mut out = BTreeSet::new();
    for p in paths {
        let Some(target) = (0..=p.len()).rev().map(|n| p[..n].to_vec()).find(|m| all.contains(m)) else { continue };
        let related = target.starts_with(me) || me.starts_with(&target);
        if !related {
            out.insert(target);
        }
    }
    out
}

/// Every import cycle among the modules under `src`, each as `a -> b -> ... -> a`.
fn cycles(src: &Path) -> Vec<String> {
    let mods = modules(src);
    let all: BTreeSet<Vec<String>> = mods.keys().cloned().collect();
    let graph: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = mods
        .iter()
        .map(|(m, file)| (m.clone(), references(m, &code(&std::fs::read_to_string(file).unwrap()), &all)))
        .collect();
    let name = |m: &[String]| if m.is_empty() { "crate".to_string() } else { m.join("::") };
    // A module is on a cycle when it reaches itself; report each cycle once, by its smallest module.
    let mut found = Vec::new();
    let mut reported: BTreeSet<Vec<String>> = BTreeSet::new();
    for start in graph.keys() {
        if reported.contains(start) {
            continue;
        }
        // Breadth-first from `start`, keeping parents, until `start` is reached again.
        let mut parent: BTreeMap<Vec<String>, Vec<String>> = BTreeMap::new();
        let mut queue = std::collections::VecDeque::from([start.clone()]);
        let mut closing = None;
        while let Some(m) = queue.pop_front() {
            for next in &graph[&m] {
                if next == start {
                    closing = Some(m.clone());
                    break;
                }
                if !parent.contains_key(next) {
                    parent.insert(next.clone(), m.clone());
                    queue.push_back(next.clone());
                }
            }
            if closing.is_some() {
                break;
            }
        }
        if let Some(mut m) = closing {
            let mut path = vec![start.clone()];
            let mut back = vec![m.clone()];
            while &m != start {
                m = parent[&m].clone();
                if &m != start {
                    back.push(m.clone());
                }
            }
            back.reverse();
            path.extend(back);
            path.push(start.clone());
            reported.extend(path.iter().cloned());
            found.push(path.iter().map(|m| name(m)).collect::<Vec<_>>().join(" -> "));
        }
    }
    found
}

#[test]
fn the_master_crates_have_no_module_import_cycles() {
    let mut all = Vec::new();
    for c in MASTER_CRATES {
        let src = root().join(c).join("src");
        assert!(src.is_dir(), "{} is missing", src.display());
        assert!(modules(&src).len() > 3, "{}: too few modules found", src.display());
        all.extend(cycles(&src).into_iter().map(|cy| format!("{c}: {cy}")));
    }
    assert!(all.is_empty(), "module import cycles:\n{}", all.join("\n"));
}

/// The Thermal physics crate too (its jacobian -> network -> viewfactor -> jacobian cycle went when
/// the lane sums moved to `lanes`).
#[test]
fn the_thermal_physics_crate_has_no_module_import_cycles() {
    let src = root().join("physics/thermal/src");
    assert!(modules(&src).len() > 10, "{}: too few modules found", src.display());
    let found = cycles(&src);
    assert!(found.is_empty(), "module import cycles in thermal-physics:\n{}", found.join("\n"));
}

#[test]
fn the_cycle_check_finds_a_cycle_through_grouped_imports_and_parents() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cyclic-crate/src");
    assert_eq!(cycles(&src), vec!["a -> b::inner -> c -> a".to_string()]);
}

#[test]
fn the_cycle_check_reads_use_trees_and_skips_comments_strings_and_relatives() {
    let all: BTreeSet<Vec<String>> =
        [vec![], vec!["a".into()], vec!["a".into(), "x".into()], vec!["b".into()], vec!["c".into()], vec!["d".into()]]
            .into();
    // `d` appears only in a comment, a string and test code; `b` and `c` follow a URL in a string
    // and character literals.
    let code = code(
        "let u = \"file://x\"; let q = '\"'; let e = '\\''; fn f<'a>(x: &'a str) {}\nuse crate::{b::{B, C}, a::x::Y};\n// crate::d::Z in a comment\nlet s = \"crate::d::Z\";\nfn f(&self) { self.g() }\nuse super::c::*;\n#[cfg(test)]\nuse crate::d;",
    );
    let me = vec!["a".to_string()];
    let refs: Vec<Vec<String>> = references(&me, &code, &all).into_iter().collect();
    // `a::x` is a child of `a` (containment), `super::c` from `a` is the root's `c`.
    assert_eq!(refs, vec![vec!["b".to_string()], vec!["c".to_string()]]);
    let me = vec!["a".to_string(), "x".to_string()];
    let refs: Vec<Vec<String>> = references(&me, "use super::super::b::B;", &all).into_iter().collect();
    assert_eq!(refs, vec![vec!["b".to_string()]]);
}
