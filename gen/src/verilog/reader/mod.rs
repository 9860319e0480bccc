//! The one reader of the Verilog perch emits: rust-hdl's netlist as
//! `verilog::emit` rewrites it, the wrapper, and yosys's gate-level
//! netlist of it (escaped identifiers unescaped). Everything in `gen` that
//! looks at that text (the emitter's rewrites, the width rewriter, the
//! testbenches' paths, the formal wrappers' ports) reads it through here.
//!
//! It reads lines, not a full Verilog grammar: rust-hdl writes one
//! declaration, instance head, port connection or statement per line, and
//! its text is all this reader has to understand (docs/design.md, "The
//! reader of the emitted Verilog", says why not rust-hdl's AST). Modules,
//! declarations, instances and connections are here; expressions and
//! statements in `expr`.

pub(crate) mod expr;
#[cfg(test)]
mod keywords;

use super::paths::HierPath;
use super::wrapper::CORE_INSTANCE;
use crate::base::ports::Dir;
use std::collections::HashMap;

/// One `module ... endmodule` block: its name and its text, `endmodule`
/// without rust-hdl's trailing `// name` (which would keep twins apart).
pub(crate) struct Module {
    pub name: String,
    pub text: String,
}

/// The modules of `text`, in order.
pub(crate) fn modules(text: &str) -> Vec<Module> {
    let mut out = vec![];
    let mut current: Option<Module> = None;
    for line in text.lines() {
        if let Some(name) = module_head(line) {
            current = Some(Module {
                name: name.to_string(),
                text: String::new(),
            });
        }
        if let Some(m) = current.as_mut() {
            let line = if line.trim_start().starts_with("endmodule") {
                "endmodule"
            } else {
                line.trim_end()
            };
            m.text.push_str(line);
            m.text.push('\n');
            if line == "endmodule" {
                out.push(current.take().expect("in a module"));
            }
        }
    }
    out
}

/// The module a `module name(...` line begins.
pub(crate) fn module_head(line: &str) -> Option<&str> {
    let rest = line.strip_prefix("module ")?;
    Some(rest.split('(').next().unwrap_or(rest).trim())
}

/// What a declaration declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Input,
    Output,
    Reg,
    Wire,
    /// Only one with a sized value (`localparam  k = 4'h3;`): an enum's
    /// unsized values have no width.
    Localparam,
}

/// A declaration line: `    output reg  [14:0] data_out;`,
/// `    reg[14:0] mem[63:0];` (a memory: its word width),
/// `    localparam  sign = 20'h80000;`, yosys's `wire [2:0] \\phase$q ;`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Decl {
    pub kind: Kind,
    /// `output reg`: an output the module assigns in a process.
    pub reg: bool,
    pub name: String,
    pub width: u32,
    pub memory: bool,
}

/// The declaration on `line`, if it is one.
pub(crate) fn declaration(line: &str) -> Option<Decl> {
    let t = normalize(line);
    let t = t.split("/*").next().unwrap_or(&t).trim();
    if let Some(rest) = t.strip_prefix("localparam") {
        let (name, value) = rest.split_once('=')?;
        let value = value.trim().trim_end_matches(';');
        let width = value.split_once('\'')?.0.parse().ok()?;
        return Some(Decl {
            kind: Kind::Localparam,
            reg: false,
            name: name.trim().to_string(),
            width,
            memory: false,
        });
    }
    let (kind, reg, rest) = [
        ("input wire", Kind::Input, false),
        ("output reg", Kind::Output, true),
        ("output wire", Kind::Output, false),
        ("input", Kind::Input, false),
        ("output", Kind::Output, false),
        ("reg", Kind::Reg, true),
        ("wire", Kind::Wire, false),
    ]
    .iter()
    .find_map(|(k, kind, reg)| {
        let rest = t.strip_prefix(k).filter(|r| r.starts_with([' ', '[']))?;
        Some((*kind, *reg, rest))
    })?;
    let rest = rest.trim().trim_end_matches(';').trim_end();
    let (width, rest) = match rest.strip_prefix('[') {
        Some(r) => {
            let (range, rest) = r.split_once(']')?;
            let (hi, lo) = range.split_once(':')?;
            let (hi, lo): (u32, u32) = (hi.trim().parse().ok()?, lo.trim().parse().ok()?);
            (hi.abs_diff(lo) + 1, rest)
        }
        None => (1, rest),
    };
    let rest = rest.trim();
    let name = rest.split('[').next()?.trim();
    (!name.is_empty() && !name.contains([' ', ',', '='])).then(|| Decl {
        kind,
        reg,
        name: name.to_string(),
        width,
        memory: name.len() < rest.len(),
    })
}

#[cfg(test)]
/// Every module, instance, port, net and localparam of `text` named with a
/// word Verilog or SystemVerilog reserves, as `module: name`.
pub(crate) fn reserved_names(text: &str) -> Vec<String> {
    let mut found = vec![];
    for m in modules(text) {
        for line in m.text.lines() {
            let mut names: Vec<String> = [module_head(line), instance(line).map(|(_, i)| i)]
                .into_iter()
                .flatten()
                .chain(localparam_name(line))
                .map(str::to_string)
                .collect();
            names.extend(declaration(line).map(|d| d.name));
            names.dedup();
            for name in names {
                if keywords::RESERVED.contains(&name.as_str()) {
                    found.push(format!("{}: {name}", m.name));
                }
            }
        }
    }
    found
}

/// The name a `localparam` line declares, sized or not.
pub(crate) fn localparam_name(line: &str) -> Option<&str> {
    let (name, _) = line.trim().strip_prefix("localparam")?.split_once('=')?;
    Some(name.trim())
}

/// The module type and instance name of an instantiation line
/// (`    type inst(`): rust-hdl's types have a `$`, perch's begin `perch_`.
pub(crate) fn instance(line: &str) -> Option<(&str, &str)> {
    let t = line.trim_start();
    let mut parts = t.split(' ');
    let ty = parts.next()?;
    let inst = parts.next()?;
    let named = ty.contains('$') || ty.starts_with("perch_");
    (parts.next().is_none() && inst.ends_with('(') && named).then(|| (ty, &inst[..inst.len() - 1]))
}

/// The port and net of a connection line (`        .d(x$d),`).
pub(crate) fn connection(line: &str) -> Option<(&str, &str)> {
    let rest = line.trim().strip_prefix('.')?;
    let (port, net) = rest.split_once('(')?;
    Some((port, net.trim_end_matches(',').trim_end_matches(')')))
}

/// How often `name` occurs in `text` as a whole identifier.
pub(crate) fn uses(text: &str, name: &str) -> usize {
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '$';
    text.match_indices(name)
        .filter(|(i, _)| {
            let before = text[..*i].chars().next_back();
            let after = text[i + name.len()..].chars().next();
            !before.is_some_and(is_ident) && !after.is_some_and(is_ident)
        })
        .count()
}

/// A line of an always or initial block with no operation to rewrite: block
/// structure, case selectors and labels (a case compares unsigned values
/// zero-extended, as rust-hdl does), event controls, comments.
pub(crate) fn structural(t: &str) -> bool {
    const WORDS: [&str; 8] = [
        "",
        "begin",
        "end",
        "else begin",
        "end else begin",
        "endcase",
        "endmodule",
        "endfunction",
    ];
    WORDS.contains(&t)
        || t.starts_with("//")
        || t.starts_with("always @(")
        || t == "always @*"
        || t == ");"
        || (t.starts_with('.') && t.trim_end_matches(',').ends_with(')'))
        || instance(t).is_some()
        || t.strip_suffix(':').is_some_and(|label| {
            !label.is_empty()
                && label
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '$' || c == '\'')
        })
        || t == "initial begin"
        || (t.starts_with("case (") && t.ends_with(')'))
        || (t.ends_with(": begin") && !t.contains('='))
        || t.starts_with("function ")
        || t.starts_with("input ")
}

/// The ports of `module` in `text`, in order: direction, width, name.
pub(crate) fn ports(text: &str, module: &str) -> Option<Vec<(Dir, usize, String)>> {
    let m = modules(text).into_iter().find(|m| m.name == module)?;
    // A function's inputs are not the module's.
    let mut in_function = false;
    let ports = m
        .text
        .lines()
        .filter(|l| {
            let t = l.trim();
            in_function = (in_function || t.starts_with("function ")) && t != "endfunction";
            !in_function
        })
        .filter_map(declaration)
        .filter_map(|d| {
            let dir = match d.kind {
                Kind::Input => Dir::Input,
                Kind::Output => Dir::Output,
                _ => return None,
            };
            Some((dir, d.width as usize, d.name))
        })
        .collect();
    Some(ports)
}

/// The initial value of a rust-hdl `DFF` module (`module X(d,q,clock)` doing
/// `q <= d` on the clock), when `m` is one and its value is a plain literal.
pub(crate) fn dff_initial_value(m: &Module) -> Option<String> {
    if !is_dff(m)
        || !m
            .text
            .contains("always @(posedge clock) begin\n       q <= d;\n    end")
    {
        return None;
    }
    let after = m.text.split("initial begin\n").nth(1)?;
    let value = after
        .lines()
        .next()?
        .trim()
        .strip_prefix("q = ")?
        .strip_suffix(';')?;
    let literal = value.split_once("'h").is_some_and(|(w, v)| {
        w.chars().all(|c| c.is_ascii_digit()) && v.chars().all(|c| c.is_ascii_hexdigit())
    });
    literal.then(|| value.to_string())
}

/// Whether `m` is one of rust-hdl's `DFF` modules (one per width).
pub(crate) fn is_dff(m: &Module) -> bool {
    m.text
        .starts_with(&format!("module {}(d,q,clock);", m.name))
}

/// One module as `Netlist` holds it: its instances (name → module) and its
/// nets (name → width in bits).
type Scope = (HashMap<String, String>, HashMap<String, usize>);

/// What the emitted text declares: per module, its instances and nets.
pub struct Netlist {
    modules: HashMap<String, Scope>,
}

impl Netlist {
    pub fn read(verilog: &str) -> Netlist {
        let mut modules = HashMap::new();
        type Module = (String, HashMap<String, String>, HashMap<String, usize>);
        let mut current: Option<Module> = None;
        for raw in verilog.lines() {
            let line = &normalize(raw);
            if let Some(rest) = line.strip_prefix("module ") {
                let name = rest.split('(').next().unwrap_or(rest).trim().to_string();
                current = Some((name, HashMap::new(), HashMap::new()));
                continue;
            }
            let Some((_, instances, nets)) = current.as_mut() else {
                continue;
            };
            let t = line.trim();
            if t.starts_with("endmodule") {
                let (name, i, n) = current.take().expect("in a module");
                modules.insert(name, (i, n));
            } else if let Some((ty, inst)) = instance(line) {
                instances.insert(inst.to_string(), ty.to_string());
            } else if let Some(d) = declaration(t).filter(|d| d.kind != Kind::Localparam) {
                nets.insert(d.name, d.width as usize);
            }
        }
        Netlist { modules }
    }

    /// Whether `path` names a net of the design below `perch_top`.
    pub fn resolves(&self, path: &HierPath) -> bool {
        self.width(path).is_some()
    }

    /// The width of the net `path` names, if it is there.
    pub fn width(&self, path: &HierPath) -> Option<usize> {
        let module = self.module_of(&path.instances)?;
        self.modules.get(module)?.1.get(&path.net).copied()
    }

    /// The module of the instance `instances` names, from the core down
    /// (the core's own module for none).
    pub fn module_of<S: AsRef<str>>(&self, instances: &[S]) -> Option<&str> {
        let mut module = self.modules.get_key_value("perch_top")?.0.as_str();
        for inst in std::iter::once(CORE_INSTANCE).chain(instances.iter().map(|s| s.as_ref())) {
            module = self.modules.get(module)?.0.get(inst)?.as_str();
        }
        Some(module)
    }

    /// An error naming every path that does not resolve.
    pub fn check(&self, paths: &[HierPath]) -> Result<(), String> {
        let missing: Vec<String> = paths
            .iter()
            .filter(|p| !self.resolves(p))
            .map(HierPath::verilog)
            .collect();
        if missing.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "the emitted Verilog has no {}: the testbench's paths and the design disagree",
                missing.join(", ")
            ))
        }
    }
}

/// A line of yosys's netlist in rust-hdl's spelling: escaped identifiers
/// (`\\phase$q `) unescaped, `name (` as `name(`.
fn normalize(line: &str) -> String {
    let mut out = line.replace('\\', "");
    while out.contains(" (") && !out.trim_start().starts_with('.') {
        let before = out.clone();
        out = out.replace(" (", "(");
        if out == before {
            break;
        }
    }
    out
}

#[cfg(test)]
mod reserved_tests {
    use super::reserved_names;
    use crate::verilog;
    use perch_hdl::{Controller, Params, ThresholdMode};

    /// Verilator and yosys refuse a block port named `cell` or `begin` with
    /// a syntax error far from its cause; this names it.
    #[test]
    fn no_emitted_name_is_a_reserved_word_and_one_that_is_is_named() {
        let mut p = Params::default();
        p.binarize.mode = ThresholdMode::Otsu;
        p.yaw.controller = Controller::Pid;
        p.validate().unwrap();
        for p in [Params::default(), p] {
            let v = verilog::emit(&p);
            assert_eq!(reserved_names(&v), Vec::<String>::new());
        }
        let twin = "module perch_run(clock,cell);\n    input wire  clock;\n    output reg  [8:0] cell;\n    localparam  begin = 1'b1;\nendmodule\n";
        assert_eq!(
            reserved_names(twin),
            ["perch_run: cell", "perch_run: begin"]
        );
    }
}
