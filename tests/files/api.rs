//! The shape of the crate's API, read from `src/` (CONTRIBUTING.md, "Rules that keep it so"):
//!
//! - no two public types share a name: every `pub struct`, `enum`, `type`, `trait` or `union` of
//!   a public module, and every type a public module re-exports (`pub use`), is one definition
//!   per name, whichever path reaches it;
//! - nothing is renamed on import (`use a::X as Y`; `as _` is no name): a name that reads wrong
//!   where it is used is renamed where it is defined;
//! - the other stages use `htn` through what `htn/mod.rs` re-exports, never through one of its
//!   internal modules (`crate::htn::search::...`).
//!
//! The module tree is followed from `src/lib.rs` as rustc does (`mod x;` in `a.rs` or
//! `a/mod.rs`); items are the lines at column 0 (what rustfmt leaves there: top-level items, not
//! those of an `impl` or an inline `mod tests`).

use libtest_mimic::{Failed, Trial};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

pub fn trials() -> Vec<Trial> {
    vec![
        Trial::test("api::no_two_public_types_share_a_name", unique_names),
        Trial::test("api::nothing_is_renamed_on_import", no_import_renames),
        Trial::test("api::stages_use_htn_through_its_api", htn_through_its_api),
    ]
}

/// Passes when `found` is empty, else fails with `what` and one line per finding.
fn none_found(found: &[String], what: &str) -> Result<(), Failed> {
    if found.is_empty() {
        Ok(())
    } else {
        Err(format!("{what}:\n{}", found.join("\n")).into())
    }
}

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// One module of the library: its path (`["htn", "search"]`), its text, whether every module
/// from the crate root to it is `pub`, and its submodules by name.
struct Module {
    path: Vec<String>,
    text: String,
    public: bool,
    children: BTreeMap<String, usize>,
    parent: Option<usize>,
}

/// Every module of the library, the crate root first.
fn modules() -> Vec<Module> {
    let mut out = vec![Module {
        path: Vec::new(),
        text: std::fs::read_to_string(src().join("lib.rs")).unwrap(),
        public: true,
        children: BTreeMap::new(),
        parent: None,
    }];
    // (module, the folder its submodules' files are in)
    let mut todo = vec![(0, src())];
    while let Some((m, dir)) = todo.pop() {
        let lines: Vec<String> = out[m].text.lines().map(str::to_string).collect();
        for (i, line) in lines.iter().enumerate() {
            let Some((public, name)) = module_declaration(line) else {
                continue;
            };
            let test_only = i > 0 && lines[i - 1].trim() == "#[cfg(test)]";
            if test_only {
                continue;
            }
            let (file, child_dir) = if dir.join(format!("{name}.rs")).is_file() {
                (dir.join(format!("{name}.rs")), dir.join(&name))
            } else {
                (dir.join(&name).join("mod.rs"), dir.join(&name))
            };
            let text = std::fs::read_to_string(&file)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            let mut path = out[m].path.clone();
            path.push(name.clone());
            let public = public && out[m].public;
            out.push(Module {
                path,
                text,
                public,
                children: BTreeMap::new(),
                parent: Some(m),
            });
            let id = out.len() - 1;
            out[m].children.insert(name, id);
            todo.push((id, child_dir));
        }
    }
    out
}

/// `mod x;` at column 0: whether it is `pub` (not `pub(crate)`) and its name.
fn module_declaration(line: &str) -> Option<(bool, String)> {
    let (public, rest) = if let Some(r) = line.strip_prefix("pub mod ") {
        (true, r)
    } else if let Some(r) = line.strip_prefix("pub(crate) mod ") {
        (false, r)
    } else if let Some(r) = line.strip_prefix("pub(super) mod ") {
        (false, r)
    } else {
        (false, line.strip_prefix("mod ")?)
    };
    let name = rest.strip_suffix(';')?;
    is_ident(name).then(|| (public, name.to_string()))
}

fn is_ident(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// A type's name (`Planner`), not a constant's (`MAX_DEPTH`) or a function's.
fn is_type_name(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_uppercase()) && s.chars().any(|c| c.is_ascii_lowercase())
}

/// The types a module defines as `pub` at its top level.
fn definitions(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in text.lines() {
        for kind in ["struct", "enum", "type", "trait", "union"] {
            let Some(rest) = line.strip_prefix(&format!("pub {kind} ")) else {
                continue;
            };
            let end = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            if is_type_name(&rest[..end]) {
                out.push(rest[..end].to_string());
            }
        }
    }
    out
}

/// The paths a module re-exports publicly (`pub use a::{b::C, D};` gives `a::b::C` and `a::D`),
/// each with the name it is known by there.
fn reexports(text: &str) -> Vec<(Vec<String>, String)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("\npub use ") {
        let body = &rest[at + "\npub use ".len()..];
        let end = body.find(';').unwrap_or(body.len());
        // `a as b` keeps its meaning once the spaces are gone
        let tree = body[..end].replace(" as ", "@");
        let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
        use_tree(&tree, &mut Vec::new(), &mut out);
        rest = &body[end..];
    }
    out
}

/// Expands one use tree (without spaces) under `prefix`.
fn use_tree(tree: &str, prefix: &mut Vec<String>, out: &mut Vec<(Vec<String>, String)>) {
    if let Some(open) = tree.find('{') {
        let depth = prefix.len();
        prefix.extend(
            tree[..open]
                .split("::")
                .filter(|s| !s.is_empty())
                .map(str::to_string),
        );
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        for item in split_top(inner) {
            use_tree(item, prefix, out);
        }
        prefix.truncate(depth);
        return;
    }
    let (path, alias) = match tree.split_once('@') {
        Some((p, a)) => (p, Some(a)),
        None => (tree, None),
    };
    let mut full = prefix.clone();
    full.extend(path.split("::").map(str::to_string));
    let name = alias.map_or_else(|| full.last().cloned().unwrap_or_default(), str::to_string);
    out.push((full, name));
}

fn is_ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The items of a brace group, split at its top-level commas.
fn split_top(s: &str) -> Vec<&str> {
    let (mut out, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out.retain(|x| !x.is_empty());
    out
}

/// Where a type re-exported by module `m` as `path` is defined: its module's path and name
/// (`htn::search::Limit`), or the path itself when it leaves the crate.
fn definition(modules: &[Module], m: usize, path: &[String], depth: usize) -> String {
    let mut at = m;
    let (last, dirs) = path.split_last().expect("a use path has a name");
    for (i, seg) in dirs.iter().enumerate() {
        at = match seg.as_str() {
            "crate" if i == 0 => 0,
            "self" if i == 0 => at,
            "super" => modules[at].parent.unwrap_or(0),
            s => match modules[at].children.get(s) {
                Some(&c) => c,
                None => return path.join("::"),
            },
        };
    }
    let here = &modules[at];
    if definitions(&here.text).contains(last) || depth > 8 {
        return format!("{}::{last}", here.path.join("::"));
    }
    match reexports(&here.text).iter().find(|(_, n)| n == last) {
        Some((p, _)) => definition(modules, at, p, depth + 1),
        None => format!("{}::{last}", here.path.join("::")),
    }
}

fn unique_names() -> Result<(), Failed> {
    let modules = modules();
    // name -> definition -> the public paths that reach it
    let mut names: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for (i, m) in modules.iter().enumerate().filter(|(_, m)| m.public) {
        let shown = |name: &str| {
            let mut p = vec!["aerie".to_string()];
            p.extend(m.path.iter().cloned());
            p.push(name.to_string());
            p.join("::")
        };
        for name in definitions(&m.text) {
            let def = format!("{}::{name}", m.path.join("::"));
            let paths = names
                .entry(name.clone())
                .or_default()
                .entry(def)
                .or_default();
            paths.insert(shown(&name));
        }
        for (path, name) in reexports(&m.text) {
            if !is_type_name(&name) {
                continue;
            }
            let def = definition(&modules, i, &path, 0);
            let paths = names
                .entry(name.clone())
                .or_default()
                .entry(def)
                .or_default();
            paths.insert(shown(&name));
        }
    }
    let twice: Vec<String> = names
        .iter()
        .filter(|(_, defs)| defs.len() > 1)
        .map(|(name, defs)| {
            let paths: Vec<String> = defs
                .values()
                .map(|p| p.iter().cloned().collect::<Vec<_>>().join(" = "))
                .collect();
            format!("  {name}: {}", paths.join(", "))
        })
        .collect();
    eprintln!("{} public type names", names.len());
    none_found(
        &twice,
        "public types that share a name (rename one where it is defined)",
    )
}

/// Every `.rs` file under `dir`, recursively, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = crate::support::corpus::walk(dir);
    files.retain(|p| p.extension().is_some_and(|e| e == "rs"));
    files
}

fn htn_through_its_api() -> Result<(), Failed> {
    let modules = modules();
    let htn = modules[0].children["htn"];
    let internal: BTreeSet<&str> = modules[htn].children.keys().map(String::as_str).collect();
    assert!(internal.contains("search"), "htn's modules: {internal:?}");
    let mut found = Vec::new();
    for file in rust_files(&src()) {
        if file.starts_with(src().join("htn")) {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for (at, _) in text.match_indices("htn::") {
            let rest = &text[at + "htn::".len()..];
            // `htn::{a::b, C}`: the first segment of each item
            let firsts: Vec<String> = match rest.strip_prefix('{') {
                Some(group) => split_top(&group[..group.find('}').unwrap_or(group.len())])
                    .into_iter()
                    .map(|item| item.trim().to_string())
                    .collect(),
                None => vec![rest.to_string()],
            };
            for first in firsts {
                let end = first
                    .find(|c: char| !is_ident_char(c))
                    .unwrap_or(first.len());
                let seg = &first[..end];
                if internal.contains(seg) {
                    let line = text[..at].matches('\n').count() + 1;
                    let shown = file.strip_prefix(src()).unwrap().display();
                    found.push(format!("  src/{shown}:{line}: htn::{seg}::"));
                }
            }
        }
    }
    none_found(
        &found,
        "stages that reach into htn's internal modules (use what htn/mod.rs re-exports)",
    )
}

/// `X as Y` in the `use` declarations of `text` (`Y` not `_`), with their lines.
fn import_renames(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        let decl = line.trim_start();
        let decl = decl
            .strip_prefix("pub ")
            .or_else(|| decl.strip_prefix("pub(crate) "))
            .or_else(|| decl.strip_prefix("pub(super) "))
            .unwrap_or(decl);
        if decl.starts_with("use ") {
            let start = at + line.len() - decl.len();
            let end = text[start..].find(';').map_or(text.len(), |e| start + e);
            let words: Vec<&str> = text[start..end]
                .split(|c: char| c.is_whitespace() || c == ',' || c == '{' || c == '}')
                .filter(|w| !w.is_empty())
                .collect();
            for w in words.windows(3).filter(|w| w[1] == "as" && w[2] != "_") {
                let line = text[..start].matches('\n').count() + 1;
                out.push((line, format!("{} as {}", w[0], w[2])));
            }
        }
        at += line.len();
    }
    out
}

fn no_import_renames() -> Result<(), Failed> {
    assert_eq!(
        import_renames("use a::{b::C as D, E as _};\npub use f::G as H;\n"),
        [(1, "b::C as D".to_string()), (2, "f::G as H".to_string())]
    );
    let mut found = Vec::new();
    for file in rust_files(&src()) {
        let text = std::fs::read_to_string(&file).unwrap();
        for (line, rename) in import_renames(&text) {
            let shown = file.strip_prefix(src()).unwrap().display();
            found.push(format!("  src/{shown}:{line}: {rename}"));
        }
    }
    none_found(
        &found,
        "names renamed on import (rename the item where it is defined instead)",
    )
}
