//! The module graph of a crate, and the check that it is one-way.
//!
//! The sources are read as text, not compiled. Each file is a module (`lib.rs` the root,
//! `a.rs` and `a/mod.rs` the module `a`, `a/b.rs` the module `a::b`). Every path in it that
//! starts with `crate::`, `super::` or `self::` (in a `use`, braced lists expanded, or inline
//! in the code) is resolved to the module it names: the longest run of module names, with
//! the re-exports of the root (`pub use ring::{model, ...}`, `pub use model::{Model, ...}`)
//! followed to where they point. An edge between a module and its own ancestor or descendant
//! is the folder's business (a folder is one unit to its siblings) and is not counted; any
//! other edge becomes an edge between the two siblings under their common parent.
//!
//! The rule, at every folder (the root included):
//! - If the folder's file (`lib.rs` or `mod.rs`) has an order table (its doc's rows
//!   `` | [`name`] | ``, `` | `name` | `` or `` | [`mod@name`] | ``), every child module is in it
//!   and each uses only those above it.
//! - Without a table, the children's graph has no cycle.
//!
//! [`check`] returns every violation, each with one file:line that makes it.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path (`["ring", "model"]`; the root is empty).
pub type ModPath = Vec<String>;

/// The parsed crate: its modules with their files, the root's re-exports, the edges.
#[derive(Debug, Default)]
pub struct Graph {
    /// Every module, with its file.
    pub modules: BTreeMap<ModPath, PathBuf>,
    /// The edges `from → to` between modules, with one `file:line` of each.
    pub edges: BTreeMap<(ModPath, ModPath), String>,
}

fn module_path(rel: &Path) -> ModPath {
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap_or_default();
    let stem = last.trim_end_matches(".rs");
    if stem != "lib" && stem != "mod" && stem != "main" {
        parts.push(stem.to_string());
    }
    parts
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for e in std::fs::read_dir(dir)? {
        let p = e?.path();
        if p.is_dir() {
            sources(&p, out)?;
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    Ok(())
}

/// The code of a source, without comments, string and char literals (so that a `crate::` in
/// a doc or a message is not an edge), line by line.
fn code_lines(text: &str) -> Vec<String> {
    #[derive(PartialEq)]
    enum In {
        Code,
        Block(usize),
        Str,
        Raw(usize),
    }
    let mut out = vec![];
    let mut state = In::Code;
    for line in text.lines() {
        let c: Vec<char> = line.chars().collect();
        let mut code = String::new();
        let mut i = 0;
        while i < c.len() {
            let at = |k: usize| c.get(i + k).copied();
            match state {
                In::Block(depth) => {
                    if c[i] == '*' && at(1) == Some('/') {
                        state = if depth == 1 {
                            In::Code
                        } else {
                            In::Block(depth - 1)
                        };
                        i += 1;
                    } else if c[i] == '/' && at(1) == Some('*') {
                        state = In::Block(depth + 1);
                        i += 1;
                    }
                }
                In::Str => {
                    if c[i] == '\\' {
                        i += 1;
                    } else if c[i] == '"' {
                        state = In::Code;
                    }
                }
                In::Raw(hashes) => {
                    if c[i] == '"' && (1..=hashes).all(|k| at(k) == Some('#')) {
                        state = In::Code;
                        i += hashes;
                    }
                }
                In::Code => {
                    let prev_ident = i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_');
                    if c[i] == '/' && at(1) == Some('/') {
                        break;
                    } else if c[i] == '/' && at(1) == Some('*') {
                        state = In::Block(1);
                        i += 1;
                    } else if c[i] == '"' {
                        state = In::Str;
                    } else if c[i] == 'r' && !prev_ident && matches!(at(1), Some('"' | '#')) {
                        let hashes = c[i + 1..].iter().take_while(|x| **x == '#').count();
                        if at(1 + hashes) == Some('"') {
                            state = In::Raw(hashes);
                            i += 1 + hashes;
                        } else {
                            code.push(c[i]);
                        }
                    } else if c[i] == '\'' && at(1) == Some('\\') {
                        // An escaped char literal: to its closing quote.
                        i += 2;
                        while i < c.len() && c[i] != '\'' {
                            i += 1;
                        }
                    } else if c[i] == '\'' && at(2) == Some('\'') {
                        i += 2; // a char literal
                    } else {
                        code.push(c[i]);
                    }
                }
            }
            i += 1;
        }
        out.push(code);
    }
    out
}

/// Expands a use tree (`a::{b, c::{d, e}}`) into its paths.
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        let path = tree.split(" as ").next().unwrap_or("").trim();
        return vec![path.to_string()];
    };
    let prefix = &tree[..open];
    let body = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let (mut depth, mut item, mut items) = (0, String::new(), vec![]);
    for ch in body.chars() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(std::mem::take(&mut item));
                continue;
            }
            _ => {}
        }
        item.push(ch);
    }
    items.push(item);
    items
        .iter()
        .filter(|i| !i.trim().is_empty())
        .flat_map(|i| expand(i))
        .map(|p| format!("{prefix}{p}"))
        .collect()
}

/// The paths a line of code names after `crate::`, `super::` or `self::`, and those of a
/// whole `use` statement (`stmt`).
fn paths_in(code: &str) -> Vec<String> {
    let mut out = vec![];
    let bytes = code.as_bytes();
    for start in ["crate::", "super::", "self::"] {
        let mut from = 0;
        while let Some(i) = code[from..].find(start) {
            let at = from + i;
            from = at + start.len();
            // Only at a path's start (not `my_crate::`).
            if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || b"_$".contains(&bytes[at - 1])) {
                continue;
            }
            if at >= 2 && &code[at - 2..at] == "::" {
                continue;
            }
            let rest = &code[at..];
            // The path runs to the end of its use tree or its last segment.
            let (mut depth, mut end) = (0i32, rest.len());
            for (k, ch) in rest.char_indices() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        end = k;
                        break;
                    }
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = k + 1;
                            break;
                        }
                    }
                    c if depth == 0 && !(c.is_alphanumeric() || c == '_' || c == ':') => {
                        end = k;
                        break;
                    }
                    _ => {}
                }
            }
            out.extend(expand(&rest[..end]));
        }
    }
    out
}

/// The root's re-exports: name → the path it stands for (relative to the root).
fn reexports(root: &str) -> BTreeMap<String, Vec<String>> {
    let mut map = BTreeMap::new();
    for (_, stmt) in statements(root) {
        let s = stmt.trim_start();
        let Some(rest) = s
            .strip_prefix("pub use ")
            .or_else(|| s.strip_prefix("pub(crate) use "))
        else {
            continue;
        };
        for p in expand(rest.trim().trim_end_matches(';')) {
            let p = p.trim_start_matches("crate::").trim_start_matches("self::");
            let segs: Vec<String> = p.split("::").map(|x| x.trim().to_string()).collect();
            if let Some(name) = segs.last().filter(|n| *n != "self" && *n != "*") {
                map.insert(name.clone(), segs.clone());
            }
        }
    }
    map
}

/// The code of a source as statements, each with the (0-based) line it starts on: a `use`
/// whose `{…}` list spans lines is joined into one; every other line is its own. The one
/// joiner of the module table's re-exports and of the edges.
fn statements(text: &str) -> Vec<(usize, String)> {
    let mut out = vec![];
    let mut joined = String::new();
    let mut first = 0;
    for (ln, code) in code_lines(text).into_iter().enumerate() {
        if joined.is_empty() {
            first = ln;
        }
        joined.push_str(&code);
        joined.push(' ');
        let open = joined.matches('{').count() > joined.matches('}').count();
        if open && (joined.trim_start().starts_with("use ") || joined.contains(" use ")) {
            continue;
        }
        out.push((first, std::mem::take(&mut joined)));
    }
    if !joined.is_empty() {
        out.push((first, joined));
    }
    out
}

impl Graph {
    /// Reads the crate whose sources are under `src`.
    pub fn read(src: &Path) -> std::io::Result<Graph> {
        let mut files = vec![];
        sources(src, &mut files)?;
        files.sort();
        let mut g = Graph::default();
        for f in &files {
            let rel = f.strip_prefix(src).unwrap_or(f);
            g.modules.insert(module_path(rel), f.clone());
        }
        let root_file = ["lib.rs", "main.rs"]
            .iter()
            .map(|n| src.join(n))
            .find(|p| p.exists());
        let root_text = match &root_file {
            Some(p) => std::fs::read_to_string(p)?,
            None => String::new(),
        };
        let alias = reexports(&root_text);
        for f in &files {
            let rel = f.strip_prefix(src).unwrap_or(f);
            let from = module_path(rel);
            let text = std::fs::read_to_string(f)?;
            // A `use` list may span lines: its statement is read whole.
            for (first, stmt) in statements(&text) {
                for p in paths_in(&stmt) {
                    if let Some(to) = g.resolve(&from, &p, &alias)
                        && to != from
                    {
                        g.edges
                            .entry((from.clone(), to))
                            .or_insert_with(|| format!("{}:{}", f.display(), first + 1));
                    }
                }
            }
        }
        Ok(g)
    }

    /// The module a path names from the module `from`.
    fn resolve(
        &self,
        from: &ModPath,
        path: &str,
        alias: &BTreeMap<String, Vec<String>>,
    ) -> Option<ModPath> {
        let segs: Vec<&str> = path.split("::").map(str::trim).collect();
        let mut base: ModPath = match *segs.first()? {
            "crate" => vec![],
            "self" => from.clone(),
            "super" => {
                let mut b = from.clone();
                b.pop();
                b
            }
            _ => return None,
        };
        // (`super` in `a/b.rs` is `a`; in `a/mod.rs`, the module `a`, it is the root.)
        let mut rest = &segs[1..];
        while let Some(&"super") = rest.first() {
            base.pop();
            rest = &rest[1..];
        }
        let mut depth = 0;
        while depth < 8 {
            depth += 1;
            let Some(seg) = rest.first() else { break };
            let mut next = base.clone();
            next.push(seg.to_string());
            if self.modules.contains_key(&next) {
                base = next;
                rest = &rest[1..];
            } else if base.is_empty()
                && let Some(target) = alias.get(*seg)
            {
                // Follow the root's re-export, then go on with the rest of the path.
                let mut t: Vec<String> = target.clone();
                t.extend(rest[1..].iter().map(|s| s.to_string()));
                let joined = format!("crate::{}", t.join("::"));
                if joined == path {
                    break;
                }
                return self.resolve(&vec![], &joined, alias);
            } else {
                break;
            }
        }
        Some(base)
    }
}

/// The order table in a folder's doc: the child names in their order.
pub fn order_table(text: &str) -> Vec<String> {
    let mut out = vec![];
    for line in text.lines() {
        let Some(row) = line.trim_start().strip_prefix("//! |") else {
            continue;
        };
        let cell = row.split('|').next().unwrap_or("").trim();
        let name = cell
            .trim_start_matches('[')
            .trim_end_matches(']')
            .trim_matches('`')
            .trim_start_matches("mod@");
        if !name.is_empty() && name.chars().all(|c| c.is_alphanumeric() || c == '_') {
            out.push(name.to_string());
        }
    }
    out
}

/// The sibling edges under each folder: parent → (a → b, file:line).
pub fn sibling_edges(g: &Graph) -> BTreeMap<ModPath, BTreeMap<(String, String), String>> {
    let mut out: BTreeMap<ModPath, BTreeMap<(String, String), String>> = BTreeMap::new();
    for ((a, b), at) in &g.edges {
        let common = a.iter().zip(b).take_while(|(x, y)| x == y).count();
        if common == a.len() || common == b.len() {
            continue; // an ancestor or a descendant
        }
        out.entry(a[..common].to_vec())
            .or_default()
            .entry((a[common].clone(), b[common].clone()))
            .or_insert_with(|| at.clone());
    }
    out
}

/// A cycle in a directed graph, if there is one (its nodes in order).
pub fn find_cycle(edges: &BTreeSet<(String, String)>) -> Option<Vec<String>> {
    let nodes: BTreeSet<&String> = edges.iter().flat_map(|(a, b)| [a, b]).collect();
    let mut state: BTreeMap<&String, u8> = BTreeMap::new();
    fn visit<'a>(
        n: &'a String,
        edges: &'a BTreeSet<(String, String)>,
        state: &mut BTreeMap<&'a String, u8>,
        stack: &mut Vec<&'a String>,
    ) -> Option<Vec<String>> {
        state.insert(n, 1);
        stack.push(n);
        for (_, m) in edges.iter().filter(|(a, _)| a == n) {
            match state.get(m).copied().unwrap_or(0) {
                1 => {
                    let i = stack.iter().position(|x| *x == m).unwrap_or(0);
                    let mut c: Vec<String> = stack[i..].iter().map(|s| s.to_string()).collect();
                    c.push(m.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(m, edges, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n, 2);
        None
    }
    for n in nodes {
        if state.get(n).copied().unwrap_or(0) == 0
            && let Some(c) = visit(n, edges, &mut state, &mut vec![])
        {
            return Some(c);
        }
    }
    None
}

fn show(p: &[String]) -> String {
    if p.is_empty() {
        "crate".into()
    } else {
        p.join("::")
    }
}

/// Every violation of the rule in the crate under `src`, one message each.
pub fn check(src: &Path) -> std::io::Result<Vec<String>> {
    let g = Graph::read(src)?;
    let mut errors = vec![];
    let siblings = sibling_edges(&g);
    let folders: BTreeSet<ModPath> = g
        .modules
        .keys()
        .filter(|m| !m.is_empty())
        .map(|m| m[..m.len() - 1].to_vec())
        .collect();
    for parent in folders {
        let Some(file) = g.modules.get(&parent) else {
            continue;
        };
        let children: BTreeSet<String> = g
            .modules
            .keys()
            .filter(|m| m.len() == parent.len() + 1 && m.starts_with(&parent))
            .map(|m| m[parent.len()].clone())
            .collect();
        let table: Vec<String> = order_table(&std::fs::read_to_string(file)?)
            .into_iter()
            .filter(|n| children.contains(n))
            .collect();
        let edges = siblings.get(&parent).cloned().unwrap_or_default();
        if table.is_empty() {
            let set: BTreeSet<(String, String)> = edges.keys().cloned().collect();
            if let Some(c) = find_cycle(&set) {
                let at: Vec<String> = c
                    .windows(2)
                    .filter_map(|w| edges.get(&(w[0].clone(), w[1].clone())))
                    .cloned()
                    .collect();
                errors.push(format!(
                    "a cycle under `{}`: {} ({})",
                    show(&parent),
                    c.join(" -> "),
                    at.join(", ")
                ));
            }
            continue;
        }
        for c in &children {
            if !table.contains(c) {
                errors.push(format!(
                    "`{}` is not in the order table of {}",
                    show(&[parent.clone(), vec![c.clone()]].concat()),
                    file.display()
                ));
            }
        }
        let rank = |m: &String| table.iter().position(|x| x == m);
        for ((a, b), at) in &edges {
            if let (Some(ra), Some(rb)) = (rank(a), rank(b))
                && rb >= ra
            {
                errors.push(format!(
                    "under `{}`, {a} uses {b}, which its order table puts below it ({at})",
                    show(&parent)
                ));
            }
        }
    }
    Ok(errors)
}

/// The workspace's crates and their `flexring*` dependencies from each `Cargo.toml` under
/// `crates/`: (normal and build dependencies, dev-dependencies).
pub type CrateDeps = BTreeMap<String, (BTreeSet<String>, BTreeSet<String>)>;

/// Reads the dependencies of every crate under `crates/`.
pub fn workspace_deps(root: &Path) -> std::io::Result<CrateDeps> {
    let mut out = CrateDeps::new();
    for e in std::fs::read_dir(root.join("crates"))? {
        let dir = e?.path();
        let toml = dir.join("Cargo.toml");
        if !toml.exists() {
            continue;
        }
        let text = std::fs::read_to_string(&toml)?;
        let (mut name, mut section) = (String::new(), String::new());
        let (mut normal, mut dev) = (BTreeSet::new(), BTreeSet::new());
        for line in text.lines() {
            let l = line.trim();
            if l.starts_with('[') {
                section = l.trim_matches(['[', ']']).to_string();
                continue;
            }
            if section == "package"
                && let Some(v) = l.strip_prefix("name")
            {
                name = v
                    .trim_start_matches([' ', '='])
                    .trim_matches('"')
                    .to_string();
            }
            let dep: String = l
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '-' || *c == '_')
                .collect();
            if !dep.starts_with("flexring") {
                continue;
            }
            match section.as_str() {
                "dependencies" | "build-dependencies" => {
                    normal.insert(dep);
                }
                "dev-dependencies" => {
                    dev.insert(dep);
                }
                _ => {}
            }
        }
        out.insert(name, (normal, dev));
    }
    Ok(out)
}

/// Every violation of the workspace's layering: the crates' dependencies, normal, build and
/// dev, have no cycle, but for the one allowed pair: the core takes the test kit, which
/// depends on the core, as a dev-dependency.
pub fn check_workspace(deps: &CrateDeps) -> Vec<String> {
    let all: BTreeSet<(String, String)> = deps
        .iter()
        .flat_map(|(c, (n, d))| n.iter().chain(d).map(move |x| (c.clone(), x.clone())))
        .filter(|(c, d)| !(c == "flexring" && d == "flexring-testkit"))
        .collect();
    match find_cycle(&all) {
        Some(c) => vec![format!("a cycle of crates: {}", c.join(" -> "))],
        None => vec![],
    }
}
