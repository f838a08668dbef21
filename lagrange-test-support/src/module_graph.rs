//! The module graph of a crate from its sources, and the import cycles in it.
//!
//! [`ModuleGraph::read`] reads a crate's `src/` from its root file (`lib.rs` or `main.rs`), follows its `mod`
//! declarations, and collects every path its code names: `use crate::…`, `use super::…`, `use self::…`, the same
//! paths written inline (`crate::linalg::check_finite(..)`), and paths that start with the name of a child module
//! (`explicit::first_non_finite(..)`, `pub use dopri5::DormandPrince`). Comments and string literals do not count,
//! so doc links are not dependencies; `$crate` paths (in `macro_rules!`) and paths into other crates are skipped.
//! Modules under `#[cfg(test)]` (unit tests, inline or in a file of their own) are left out: a module's tests may
//! use the modules above it to build their inputs without the module itself depending on them.
//!
//! # The graph
//!
//! A node is a module with a file of its own, together with the modules declared inline in that file (such as its
//! `mod tests`). A path is resolved to the module that defines what it names: `crate::a::b::X` goes to `a::b` when
//! `b` is a module of `a` and `X` is not, and a name that a module re-exports (`pub use b::X` in `a`) is followed to
//! where it comes from, so that `crate::Trajectory` and `crate::integrate::Trajectory` both name
//! `integrate::trajectory`. An edge `a::b → c` says that the file of `a::b` names something of `c`.
//!
//! # The rule
//!
//! Cycles are looked for level by level. At the crate root and in every folder (a module with child files), the
//! modules directly inside it are the nodes, each standing for itself and everything below it: at the crate's top
//! level an edge `a::b → c::d` is an edge `a → c`, and in the folder `a` it is no edge at all (its end is outside
//! `a`). The root file and a folder's `mod.rs` are the front doors of their level: they declare the modules, gather
//! their public paths and may hold items the modules share, so edges from and to them are not part of their own
//! level (they are part of the level above, as the folder they stand for). A cycle at a level means that two rooms
//! need each other: neither can be read, tested or moved without the other.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::fmt;
use std::fs;
use std::path::{Path, PathBuf};

/// A module's path inside its crate: `[]` is the crate root, `["integrate", "dopri5"]` is `integrate::dopri5`.
pub type ModulePath = Vec<String>;

/// A module path as Rust writes it, `crate` for the root.
#[must_use]
pub fn display(module: &[String]) -> String {
    if module.is_empty() { "crate".to_owned() } else { module.join("::") }
}

/// One module of the crate: declared in its own file or inline in another module's file.
#[derive(Clone, Debug, Default)]
struct Module {
    /// The module whose file holds this module's code: itself for a file module.
    file_module: ModulePath,
    /// The names of its child modules.
    children: BTreeSet<String>,
    /// The names of the items defined in it (functions, types, traits, constants, statics, macros).
    items: BTreeSet<String>,
    /// Each name its `use` declarations bind (`use path as name`, public or not: a private import is visible to
    /// the module's children), with the path as written.
    bindings: BTreeMap<String, Vec<String>>,
    /// The paths of its glob imports, `use path::*`, as written.
    globs: Vec<Vec<String>>,
}

/// A module's file and the paths its code names, before resolution.
#[derive(Clone, Debug)]
struct Source {
    /// The file, relative to the crate's directory.
    file: PathBuf,
    /// The named paths: the logical module the path is written in, the path as written and its line.
    paths: Vec<(ModulePath, Vec<String>, usize)>,
}

/// One dependency of a file on another module, with where it is written, for reports.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Edge {
    /// The module of the file that names the path.
    pub from: ModulePath,
    /// The module that defines what the path names.
    pub to: ModulePath,
    /// The file and line of the first place that names it.
    pub at: String,
    /// The path as written, for example `crate::integrate::Trajectory`.
    pub path: String,
}

/// A cycle among the modules of one level: the level, the modules that need each other and the edges around one
/// cycle through them, each from the module the previous one ends in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cycle {
    /// The folder whose modules form the cycle (`[]` for the crate's top level).
    pub level: ModulePath,
    /// Every module of the level on some cycle with the others (a strongly connected component), sorted.
    pub modules: Vec<String>,
    /// The edges, one per module of the cycle; each is one place that makes it (there may be more).
    pub edges: Vec<(String, String, Edge)>,
}

impl fmt::Display for Cycle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let level =
            if self.level.is_empty() { "the top level".to_owned() } else { format!("`{}`", display(&self.level)) };
        write!(f, "{} need each other in {level}, for example:", self.modules.join(", "))?;
        for (from, to, edge) in &self.edges {
            write!(f, "\n  {from} -> {to}   ({}: `{}`)", edge.at, edge.path)?;
        }
        Ok(())
    }
}

/// The modules of a crate and the dependencies among them.
#[derive(Clone, Debug)]
pub struct ModuleGraph {
    /// The crate's name, for reports.
    pub name: String,
    modules: BTreeMap<ModulePath, Module>,
    /// Every edge between two distinct modules, one per (from, to) pair: the first place that makes it.
    pub edges: Vec<Edge>,
}

/// A failure to read a crate.
#[derive(Debug)]
pub struct ReadError(pub String);

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ReadError {}

impl ModuleGraph {
    /// Reads the crate in `dir` from `src/lib.rs`, or `src/main.rs` when it has no library.
    ///
    /// # Errors
    /// When the crate has neither root file, or a declared module has no file.
    pub fn read(dir: &Path) -> Result<Self, ReadError> {
        let root = ["src/lib.rs", "src/main.rs"]
            .iter()
            .map(|file| dir.join(file))
            .find(|path| path.is_file())
            .ok_or_else(|| ReadError(format!("{}: no src/lib.rs or src/main.rs", dir.display())))?;
        let name = dir.file_name().map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into_owned());
        let mut files = Vec::new();
        let mut pending = vec![(Vec::new(), root, true)];
        while let Some((module, path, owns_dir)) = pending.pop() {
            let text = fs::read_to_string(&path).map_err(|e| ReadError(format!("{}: {e}", path.display())))?;
            let relative = path.strip_prefix(dir).unwrap_or(&path).to_path_buf();
            // Child files of `a/mod.rs` and of the root are beside it; those of `a.rs` are in `a/`.
            let child_dir = if owns_dir {
                path.parent().map(Path::to_path_buf).unwrap_or_default()
            } else {
                path.with_extension("")
            };
            let scanned = scan(&lex(&text), &module);
            for (logical, child, attribute_path) in &scanned.declared_files {
                let mut base = child_dir.clone();
                for inline in &logical[module.len()..] {
                    base.push(inline);
                }
                let (file, owns) = match attribute_path {
                    Some(p) => (base.join(p), false),
                    None if base.join(format!("{child}.rs")).is_file() => (base.join(format!("{child}.rs")), false),
                    None => (base.join(child).join("mod.rs"), true),
                };
                if !file.is_file() {
                    return Err(ReadError(format!("{}: module `{child}` has no file", relative.display())));
                }
                let mut child_module = logical.clone();
                child_module.push(child.clone());
                pending.push((child_module, file, owns));
            }
            files.push((module, relative, scanned));
        }
        Ok(Self::from_scans(name, files))
    }

    /// Builds the graph from the files of one crate, each given by its module path and source text. The files must
    /// be those the root declares; for tests.
    #[must_use]
    pub fn from_sources(name: &str, sources: &[(&str, &str)]) -> Self {
        let files = sources
            .iter()
            .map(|&(module, text)| {
                let module: ModulePath = module.split("::").filter(|s| !s.is_empty()).map(str::to_owned).collect();
                let file = if module.is_empty() { "lib.rs".to_owned() } else { format!("{}.rs", module.join("/")) };
                let scanned = scan(&lex(text), &module);
                (module, PathBuf::from(file), scanned)
            })
            .collect();
        Self::from_scans(name.to_owned(), files)
    }

    fn from_scans(name: String, files: Vec<(ModulePath, PathBuf, Scanned)>) -> Self {
        let mut modules: BTreeMap<ModulePath, Module> = BTreeMap::new();
        let mut sources = Vec::new();
        for (file_module, file, scanned) in files {
            for (logical, declared) in scanned.modules {
                let entry = modules.entry(logical).or_default();
                entry.file_module.clone_from(&file_module);
                entry.children.extend(declared.children);
                entry.items.extend(declared.items);
                entry.bindings.extend(declared.bindings);
                entry.globs.extend(declared.globs);
            }
            sources.push(Source { file, paths: scanned.paths });
        }
        // Declared file modules are modules even before their own file is read.
        let declared: Vec<ModulePath> = modules
            .iter()
            .flat_map(|(path, m)| m.children.iter().map(move |c| [path.clone(), vec![c.clone()]].concat()))
            .collect();
        for path in declared {
            modules.entry(path.clone()).or_insert_with(|| Module { file_module: path, ..Module::default() });
        }
        let mut graph = Self { name, modules, edges: Vec::new() };
        let mut seen = BTreeSet::new();
        for source in &sources {
            for (logical, written, line) in &source.paths {
                let Some(target) = graph.resolve(logical, written, 0) else { continue };
                let from = graph.file_of(logical);
                let to = graph.file_of(&target);
                if from != to && seen.insert((from.clone(), to.clone())) {
                    let at = format!("{}:{line}", source.file.display());
                    graph.edges.push(Edge { from, to, at, path: written.join("::") });
                }
            }
        }
        graph.edges.sort();
        graph
    }

    /// The file module that holds the code of `module`.
    fn file_of(&self, module: &[String]) -> ModulePath {
        let mut path = module.to_vec();
        loop {
            if let Some(m) = self.modules.get(&path) {
                return m.file_module.clone();
            }
            if path.pop().is_none() {
                return Vec::new();
            }
        }
    }

    /// The module that defines what `written` names, seen from the logical module `at`; `None` for a path into
    /// another crate.
    fn resolve(&self, at: &[String], written: &[String], depth: usize) -> Option<ModulePath> {
        let first = written.first()?.as_str();
        let (module, rest): (ModulePath, &[String]) = match first {
            "crate" => (Vec::new(), &written[1..]),
            "self" => (at.to_vec(), &written[1..]),
            "super" => {
                let supers = written.iter().take_while(|s| *s == "super").count();
                (at[..at.len().saturating_sub(supers)].to_vec(), &written[supers..])
            }
            _ if self.modules.get(at).is_some_and(|m| m.children.contains(first) || m.bindings.contains_key(first)) => {
                (at.to_vec(), written)
            }
            _ => return None,
        };
        self.walk(module, rest, depth)
    }

    /// Follows `rest` from `module` through child modules and `use` bindings to the module that defines its last
    /// name; `None` when it leads into another crate.
    fn walk(&self, mut module: ModulePath, rest: &[String], depth: usize) -> Option<ModulePath> {
        // Bindings are followed a bounded number of times, so that a cycle of re-exports cannot loop.
        const MAX_DEPTH: usize = 16;
        for (k, segment) in rest.iter().enumerate() {
            if segment == "self" {
                continue;
            }
            let Some(current) = self.modules.get(&module) else { break };
            if current.children.contains(segment) {
                module.push(segment.clone());
                continue;
            }
            if depth >= MAX_DEPTH {
                break;
            }
            if let Some(written) = current.bindings.get(segment) {
                let target = self.resolve(&module, written, depth + 1)?;
                return self.walk(target, &rest[k + 1..], depth + 1);
            }
            if !current.items.contains(segment) {
                for glob in &current.globs {
                    if let Some(source) = self.resolve(&module, glob, depth + 1)
                        && self.defines(&source, segment)
                    {
                        return self.walk(source, &rest[k..], depth + 1);
                    }
                }
            }
            break;
        }
        Some(module)
    }

    /// Whether `module` defines, declares or imports `name`.
    fn defines(&self, module: &[String], name: &str) -> bool {
        self.modules
            .get(module)
            .is_some_and(|m| m.items.contains(name) || m.children.contains(name) || m.bindings.contains_key(name))
    }

    /// The file modules of the crate, root first.
    #[must_use]
    pub fn files(&self) -> Vec<ModulePath> {
        let files: BTreeSet<ModulePath> = self.modules.values().map(|m| m.file_module.clone()).collect();
        files.into_iter().collect()
    }

    /// Every cycle of the crate, level by level (see the [module documentation](self) for the rule); empty when the
    /// modules of every level form a directed acyclic graph.
    #[must_use]
    pub fn cycles(&self) -> Vec<Cycle> {
        let files = self.files();
        // The levels are the root and every file module with child files.
        let levels: Vec<&ModulePath> =
            files.iter().filter(|f| files.iter().any(|g| g.len() == f.len() + 1 && g.starts_with(f))).collect();
        let mut cycles = Vec::new();
        for level in levels {
            let inside =
                |m: &ModulePath| (m.len() > level.len() && m.starts_with(level)).then(|| m[level.len()].clone());
            let mut graph: BTreeMap<String, BTreeMap<String, &Edge>> = BTreeMap::new();
            for edge in &self.edges {
                if let (Some(a), Some(b)) = (inside(&edge.from), inside(&edge.to))
                    && a != b
                {
                    graph.entry(a).or_default().entry(b).or_insert(edge);
                }
            }
            for component in strongly_connected(&graph) {
                if component.len() > 1 {
                    let edges = shortest_cycle(&graph, &component);
                    cycles.push(Cycle { level: level.clone(), modules: component, edges });
                }
            }
        }
        cycles
    }
}

/// The strongly connected components of a small graph (Tarjan's algorithm), each sorted.
fn strongly_connected(graph: &BTreeMap<String, BTreeMap<String, &Edge>>) -> Vec<Vec<String>> {
    struct State<'g> {
        graph: &'g BTreeMap<String, BTreeMap<String, &'g Edge>>,
        index: BTreeMap<&'g str, usize>,
        low: BTreeMap<&'g str, usize>,
        stack: Vec<&'g str>,
        on_stack: BTreeSet<&'g str>,
        components: Vec<Vec<String>>,
    }
    fn visit<'g>(state: &mut State<'g>, node: &'g str) {
        let n = state.index.len();
        state.index.insert(node, n);
        state.low.insert(node, n);
        state.stack.push(node);
        state.on_stack.insert(node);
        if let Some(next) = state.graph.get(node) {
            for target in next.keys() {
                let target = target.as_str();
                if !state.index.contains_key(target) {
                    visit(state, target);
                    let low = state.low[node].min(state.low[target]);
                    state.low.insert(node, low);
                } else if state.on_stack.contains(target) {
                    let low = state.low[node].min(state.index[target]);
                    state.low.insert(node, low);
                }
            }
        }
        if state.low[node] == state.index[node] {
            let mut component = Vec::new();
            while let Some(top) = state.stack.pop() {
                state.on_stack.remove(top);
                component.push(top.to_owned());
                if top == node {
                    break;
                }
            }
            component.sort();
            state.components.push(component);
        }
    }
    let mut state = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        components: Vec::new(),
    };
    let nodes: BTreeSet<&str> =
        graph.iter().flat_map(|(a, next)| std::iter::once(a.as_str()).chain(next.keys().map(String::as_str))).collect();
    for node in nodes {
        if !state.index.contains_key(node) {
            visit(&mut state, node);
        }
    }
    state.components.sort();
    state.components
}

/// The shortest cycle through the first node of a strongly connected component, by breadth-first search.
fn shortest_cycle(
    graph: &BTreeMap<String, BTreeMap<String, &Edge>>,
    component: &[String],
) -> Vec<(String, String, Edge)> {
    let start = &component[0];
    let members: BTreeSet<&String> = component.iter().collect();
    let mut previous: BTreeMap<&String, &String> = BTreeMap::new();
    let mut queue = VecDeque::from([start]);
    while let Some(node) = queue.pop_front() {
        for target in graph.get(node).into_iter().flat_map(BTreeMap::keys) {
            if !members.contains(target) || previous.contains_key(target) {
                continue;
            }
            previous.insert(target, node);
            if target == start {
                let mut path = vec![start];
                let mut at = node;
                while at != start {
                    path.push(at);
                    at = previous[at];
                }
                path.push(start);
                path.reverse();
                return path.windows(2).map(|w| (w[0].clone(), w[1].clone(), graph[w[0]][w[1]].clone())).collect();
            }
            queue.push_back(target);
        }
    }
    Vec::new()
}

/// A token of Rust source, with comments, literals and white space gone.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Token {
    /// An identifier or keyword (a raw identifier without its `r#`).
    Ident(String, usize),
    /// A string literal's contents (for `#[path = "…"]`).
    Str(String),
    /// `::`.
    PathSep,
    /// Any other punctuation character.
    Punct(char),
}

/// Splits source text into [`Token`]s, dropping comments, white space, numbers, characters and lifetimes.
fn lex(text: &str) -> Vec<Token> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let (mut i, mut line) = (0, 1);
    let at = |i: usize| chars.get(i).copied().unwrap_or('\0');
    while i < chars.len() {
        let c = chars[i];
        if c == '\n' {
            line += 1;
            i += 1;
        } else if c.is_whitespace() {
            i += 1;
        } else if c == '/' && at(i + 1) == '/' {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    line += usize::from(chars[i] == '\n');
                    i += 1;
                }
            }
        } else if c == '"' {
            let (end, contents, lines) = quoted(&chars, i);
            tokens.push(Token::Str(contents));
            (i, line) = (end, line + lines);
        } else if c == '\'' {
            // A character literal ('a', '\n', '\u{7f}') or a lifetime ('a, 'static).
            if at(i + 1) == '\\' {
                // Past the quote, the backslash and the escaped character, then to the closing quote.
                i += 3;
                while i < chars.len() && chars[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if at(i + 2) == '\'' {
                i += 3;
            } else {
                i += 1;
                while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                    i += 1;
                }
            }
        } else if c.is_ascii_digit() {
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
                if at(i) == '.' && at(i + 1).is_ascii_digit() {
                    i += 1;
                }
            }
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let word: String = chars[start..i].iter().collect();
            let raw_string = matches!(word.as_str(), "r" | "br" | "cr") && matches!(at(i), '"' | '#');
            if raw_string && (at(i) == '"' || at(i + 1) == '"' || at(i + 1) == '#') {
                let hashes = chars[i..].iter().take_while(|&&c| c == '#').count();
                i += hashes + 1;
                let start = i;
                while i < chars.len() && !(chars[i] == '"' && chars[i + 1..].iter().take(hashes).all(|&c| c == '#')) {
                    line += usize::from(chars[i] == '\n');
                    i += 1;
                }
                tokens.push(Token::Str(chars[start..i.min(chars.len())].iter().collect()));
                i += hashes + 1;
            } else if matches!(word.as_str(), "b" | "c") && at(i) == '"' {
                let (end, contents, lines) = quoted(&chars, i);
                tokens.push(Token::Str(contents));
                (i, line) = (end, line + lines);
            } else if word == "b" && at(i) == '\'' {
                i += if at(i + 1) == '\\' { 4 } else { 3 };
                while i < chars.len() && chars[i - 1] != '\'' {
                    i += 1;
                }
            } else if word == "r" && at(i) == '#' {
                // A raw identifier, r#type.
                let start = i + 1;
                i += 1;
                while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                    i += 1;
                }
                tokens.push(Token::Ident(chars[start..i].iter().collect(), line));
            } else {
                tokens.push(Token::Ident(word, line));
            }
        } else if c == ':' && at(i + 1) == ':' {
            tokens.push(Token::PathSep);
            i += 2;
        } else {
            tokens.push(Token::Punct(c));
            i += 1;
        }
    }
    tokens
}

/// The end, the contents and the number of line breaks of the string literal that opens at `start`.
fn quoted(chars: &[char], start: usize) -> (usize, String, usize) {
    let mut i = start + 1;
    let mut contents = String::new();
    let mut lines = 0;
    while i < chars.len() && chars[i] != '"' {
        if chars[i] == '\\' {
            i += 1;
        }
        if let Some(&c) = chars.get(i) {
            lines += usize::from(c == '\n');
            contents.push(c);
        }
        i += 1;
    }
    (i + 1, contents, lines)
}

/// What one file declares and names.
#[derive(Debug, Default)]
struct Scanned {
    /// The modules whose code is in this file (the file's module and its inline modules), with what they declare.
    modules: BTreeMap<ModulePath, Module>,
    /// The child modules with files of their own: the logical module declaring it, the name and a `#[path]`.
    declared_files: Vec<(ModulePath, String, Option<String>)>,
    /// The paths named, with the logical module they are written in and their line.
    paths: Vec<(ModulePath, Vec<String>, usize)>,
}

/// The keywords after which an identifier names a defined item.
const ITEM_KEYWORDS: [&str; 8] = ["fn", "struct", "enum", "trait", "type", "const", "static", "union"];

/// Scans the tokens of the file of `module`: the declarations of modules, items and re-exports at each module's top,
/// and every path that starts with `crate`, `self`, `super` or an identifier (resolved later).
fn scan(tokens: &[Token], module: &ModulePath) -> Scanned {
    let mut scanned = Scanned::default();
    scanned.modules.insert(module.clone(), Module { file_module: module.clone(), ..Module::default() });
    // The inline modules open at this point, with the brace depth inside each.
    let mut stack: Vec<(ModulePath, usize)> = vec![(module.clone(), 0)];
    let mut depth = 0;
    let mut attribute_path: Option<String> = None;
    let mut cfg_test = false;
    let ident = |k: usize| match tokens.get(k) {
        Some(Token::Ident(word, _)) => Some(word.as_str()),
        _ => None,
    };
    let mut k = 0;
    while k < tokens.len() {
        let (current, top) = stack.last().cloned().unwrap_or_default();
        let at_top = depth == top;
        match &tokens[k] {
            Token::Punct('{') => depth += 1,
            Token::Punct('}') => {
                depth = depth.saturating_sub(1);
                if stack.len() > 1 && depth < top {
                    stack.pop();
                }
            }
            Token::Punct('#') if matches!(tokens.get(k + 1), Some(Token::Punct('['))) => {
                let words: Vec<Option<&str>> = (k + 2..k + 6).map(ident).collect();
                if words[0] == Some("cfg")
                    && matches!(tokens.get(k + 3), Some(Token::Punct('(')))
                    && words[2] == Some("test")
                    && matches!(tokens.get(k + 5), Some(Token::Punct(')')))
                {
                    cfg_test = true;
                }
                if ident(k + 2) == Some("path")
                    && let (Some(Token::Punct('=')), Some(Token::Str(p))) = (tokens.get(k + 3), tokens.get(k + 4))
                {
                    attribute_path = Some(p.clone());
                }
            }
            Token::Ident(word, line) => {
                let line = *line;
                let previous = k.checked_sub(1).and_then(|p| tokens.get(p));
                let after_path = matches!(previous, Some(Token::PathSep | Token::Punct('$')));
                if word == "mod" && at_top && cfg_test {
                    // A test module: skipped whole, its file is not read.
                    cfg_test = false;
                    if matches!(tokens.get(k + 2), Some(Token::Punct('{'))) {
                        k = matching_brace(tokens, k + 2);
                    }
                } else if word == "mod" && at_top {
                    if let Some(name) = ident(k + 1) {
                        let name = name.to_owned();
                        scanned.modules.entry(current.clone()).or_default().children.insert(name.clone());
                        match tokens.get(k + 2) {
                            Some(Token::Punct(';')) => {
                                scanned.declared_files.push((current.clone(), name, attribute_path.take()));
                                k += 3;
                                continue;
                            }
                            Some(Token::Punct('{')) => {
                                let mut inner = current.clone();
                                inner.push(name);
                                scanned
                                    .modules
                                    .entry(inner.clone())
                                    .or_insert_with(|| Module { file_module: module.clone(), ..Module::default() });
                                depth += 1;
                                stack.push((inner, depth));
                                k += 3;
                                continue;
                            }
                            _ => {}
                        }
                    }
                } else if word == "use" && !after_path {
                    let mut trees = Vec::new();
                    let end = use_tree(tokens, k + 1, Vec::new(), &mut trees);
                    for (path, name) in trees {
                        if at_top {
                            let entry = scanned.modules.entry(current.clone()).or_default();
                            match name {
                                UseName::Glob => entry.globs.push(path.clone()),
                                UseName::Named(name) => {
                                    entry.bindings.insert(name, path.clone());
                                }
                            }
                        }
                        scanned.paths.push((current.clone(), path, line));
                    }
                    k = end;
                    continue;
                } else if ITEM_KEYWORDS.contains(&word.as_str()) && at_top {
                    if let Some(name) = ident(k + 1) {
                        scanned.modules.entry(current.clone()).or_default().items.insert(name.to_owned());
                    }
                } else if word == "macro_rules" && at_top {
                    if let Some(name) = ident(k + 2) {
                        scanned.modules.entry(current.clone()).or_default().items.insert(name.to_owned());
                    }
                } else if !after_path
                    && matches!(tokens.get(k + 1), Some(Token::PathSep))
                    && !matches!(previous, Some(Token::Ident(p, _)) if p == "in")
                {
                    let mut trees = Vec::new();
                    let end = use_tree(tokens, k, Vec::new(), &mut trees);
                    for (path, _) in trees {
                        scanned.paths.push((current.clone(), path, line));
                    }
                    k = end;
                    continue;
                }
            }
            _ => {}
        }
        // A `#[path = "…"]` applies to the `mod` declaration it stands on, which ends before any `;` or brace.
        if matches!(tokens.get(k), Some(Token::Punct(';' | '{' | '}'))) {
            attribute_path = None;
            cfg_test = false;
        }
        k += 1;
    }
    scanned
}

/// The index of the brace that closes the one at `open`.
fn matching_brace(tokens: &[Token], open: usize) -> usize {
    let mut depth = 0;
    for (k, token) in tokens.iter().enumerate().skip(open) {
        match token {
            Token::Punct('{') => depth += 1,
            Token::Punct('}') => {
                depth -= 1;
                if depth == 0 {
                    return k;
                }
            }
            _ => {}
        }
    }
    tokens.len()
}

/// What a use tree binds: a name, or everything (`*`).
enum UseName {
    Named(String),
    Glob,
}

/// Parses the use tree (or the path) that starts at `k` below `prefix`, pushing every complete path with the name
/// it binds; returns the index after it.
fn use_tree(tokens: &[Token], mut k: usize, mut prefix: Vec<String>, out: &mut Vec<(Vec<String>, UseName)>) -> usize {
    loop {
        match tokens.get(k) {
            Some(Token::Ident(word, _)) => {
                prefix.push(word.clone());
                k += 1;
                if matches!(tokens.get(k), Some(Token::PathSep)) {
                    k += 1;
                    continue;
                }
                let mut name = word.clone();
                if matches!(tokens.get(k), Some(Token::Ident(w, _)) if w == "as") {
                    if let Some(Token::Ident(alias, _)) = tokens.get(k + 1) {
                        name.clone_from(alias);
                    }
                    k += 2;
                }
                if name == "self" {
                    prefix.pop();
                    name = prefix.last().cloned().unwrap_or_default();
                }
                out.push((prefix, UseName::Named(name)));
                return k;
            }
            Some(Token::Punct('*')) => {
                out.push((prefix, UseName::Glob));
                return k + 1;
            }
            Some(Token::Punct('{')) => {
                k += 1;
                loop {
                    match tokens.get(k) {
                        Some(Token::Punct('}')) | None => return k + 1,
                        Some(Token::Punct(',')) => k += 1,
                        Some(_) => k = use_tree(tokens, k, prefix.clone(), out),
                    }
                }
            }
            // A path that ends in `::<` (a turbofish) or in anything else names its prefix.
            _ => {
                if !prefix.is_empty() {
                    let name = prefix.last().cloned().unwrap_or_default();
                    out.push((prefix, UseName::Named(name)));
                }
                return k;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The edges of a crate given by its files, as `from -> to` lines.
    fn edges(sources: &[(&str, &str)]) -> Vec<String> {
        let graph = ModuleGraph::from_sources("test", sources);
        graph.edges.iter().map(|e| format!("{} -> {}", display(&e.from), display(&e.to))).collect()
    }

    /// The cycles of a crate given by its files, one line each: `level: a -> b -> a`.
    fn cycles(sources: &[(&str, &str)]) -> Vec<String> {
        let graph = ModuleGraph::from_sources("test", sources);
        graph
            .cycles()
            .iter()
            .map(|c| {
                let names: Vec<&str> = c.edges.iter().map(|(from, _, _)| from.as_str()).collect();
                format!("{}: {} -> {}", display(&c.level), names.join(" -> "), names[0])
            })
            .collect()
    }

    #[test]
    fn use_paths_inline_paths_and_child_paths_are_edges() {
        let root = "mod a; mod b; mod c; pub use a::X;";
        let a = "use crate::b::{self, Y}; fn f() { crate::c::g(); }";
        let b = "pub struct Y; pub mod inner { pub fn h() {} }";
        let c = "pub fn g() { super::b::inner::h() }";
        assert_eq!(edges(&[("", root), ("a", a), ("b", b), ("c", c)]), ["crate -> a", "a -> b", "a -> c", "c -> b"]);
    }

    #[test]
    fn comments_strings_macro_paths_and_other_crates_are_not_edges() {
        let root = "mod a; mod b;";
        let a = r##"
            //! See [`crate::b::Y`].
            /* crate::b::Y */
            const S: &str = "crate::b::Y";
            const R: &str = r#"crate::b::Y"#;
            macro_rules! m { () => { $crate::b::Y } }
            use nalgebra::SVector;
            fn f<'a>(x: &'a str) -> [char; 3] { ['b', '\'', '\u{7f}'] }
            fn g() { crate::b::Y; }
        "##;
        assert_eq!(edges(&[("", root), ("a", a), ("b", "pub struct Y;")]), ["a -> b"]);
        assert_eq!(ModuleGraph::from_sources("test", &[("", root), ("a", a)]).edges[0].at, "a.rs:9");
    }

    #[test]
    fn re_exports_are_followed_to_the_defining_module() {
        let root = "mod a; pub mod b; pub use b::Z; pub use b::inner::*;";
        let a = "use crate::Z; use crate::W; use crate::b::Y;";
        let b = "mod inner; pub use inner::Y; pub struct Z;";
        let inner = "pub struct Y; pub struct W;";
        assert_eq!(
            edges(&[("", root), ("a", a), ("b", b), ("b::inner", inner)]),
            ["crate -> b", "crate -> b::inner", "a -> b", "a -> b::inner", "b -> b::inner"]
        );
    }

    #[test]
    fn inline_modules_belong_to_their_file_and_super_climbs_from_them() {
        let root = "mod a; mod b;";
        let a = "pub fn f() {} mod inner { use super::*; use super::super::b::g; }";
        assert_eq!(edges(&[("", root), ("a", a), ("b", "pub fn g() {}")]), ["a -> b"]);
    }

    #[test]
    fn unit_tests_are_left_out() {
        let root = "mod a; mod b; #[cfg(test)] mod tests;";
        let a = "pub fn f() {} #[cfg(test)] mod tests { use crate::b::g; }";
        let b = "pub fn g() { crate::a::f() }";
        assert_eq!(edges(&[("", root), ("a", a), ("b", b)]), ["b -> a"]);
    }

    #[test]
    fn a_cycle_between_top_level_modules_is_found_through_their_files() {
        let root = "mod a; mod b; mod c;";
        let a = "mod x; use crate::b::B;";
        let x = "use crate::c::C;";
        let b = "pub struct B;";
        let c = "pub struct C; use crate::a::x::f;";
        assert_eq!(cycles(&[("", root), ("a", a), ("a::x", x), ("b", b), ("c", c)]), ["crate: a -> c -> a"]);
    }

    #[test]
    fn the_front_door_of_a_level_makes_no_cycle_but_siblings_in_a_folder_do() {
        // `f/mod.rs` re-exports its files and they use its items: no cycle. `f::p` and `f::q` need each other: a cycle.
        let root = "mod f;";
        let f = "mod p; mod q; pub use p::P; pub trait T {}";
        let p = "use super::T; use super::q::Q; pub struct P;";
        let q = "use crate::f::P; pub struct Q;";
        assert_eq!(cycles(&[("", root), ("f", f), ("f::p", p), ("f::q", q)]), ["f: p -> q -> p"]);
        let q = "use crate::f::T; pub struct Q;";
        assert_eq!(cycles(&[("", root), ("f", f), ("f::p", p), ("f::q", q)]), Vec::<String>::new());
    }
}
