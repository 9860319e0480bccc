//! The floors of `gen/src` as the README's table declares them, kept true:
//! every reference from one top-level unit to another points down, no two
//! units use each other, every external program starts in `base/tools.rs`,
//! and no module path is written out in an expression (the arrows are the
//! `use` lines at the top). hdl/ and sim/ keep no circle between their
//! top-level units. Each check has a broken twin it rejects.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Source files by their path under a crate's `src/` (`flows/trellis/run.rs`).
type Sources = BTreeMap<String, String>;

fn read_sources(src: &Path) -> Sources {
    fn walk(dir: &Path, src: &Path, out: &mut Sources) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, src, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path
                    .strip_prefix(src)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                out.insert(rel, std::fs::read_to_string(&path).unwrap());
            }
        }
    }
    let mut out = Sources::new();
    walk(src, src, &mut out);
    out
}

fn crate_src(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name)
        .join("src")
}

/// The top-level unit a file belongs to: its first folder, or its own name.
fn unit_of(file: &str) -> String {
    let first = file.split('/').next().unwrap();
    first.strip_suffix(".rs").unwrap_or(first).to_string()
}

/// The code the checks read: comments removed, and the unit tests at a
/// file's end (`#[cfg(test)]` then `mod NAME {`) left out.
fn code_of(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line.trim() == "#[cfg(test)]"
            && lines
                .peek()
                .is_some_and(|n| n.starts_with("mod ") && n.trim_end().ends_with('{'))
        {
            break;
        }
        let code = line.split("//").next().unwrap();
        out.push_str(code);
        out.push('\n');
    }
    out
}

/// Every path a file names from its crate's root: `crate::a::b::c` (and in
/// the binary `perch::a::b`) as `["a", "b", "c"]`, `use crate::{a::x, b}`
/// as each of its members.
fn paths_named(code: &str, root: &str) -> Vec<Vec<String>> {
    let word = |s: &str| -> Vec<String> {
        s.split("::")
            .map(|w| {
                w.trim()
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect::<String>()
            })
            .take_while(|w| !w.is_empty())
            .collect()
    };
    let prefix = format!("{root}::");
    let mut out = vec![];
    let mut at = 0;
    while let Some(i) = code[at..].find(&prefix) {
        let start = at + i;
        at = start + prefix.len();
        let before = code[..start].chars().last();
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            continue;
        }
        let rest = &code[at..];
        if let Some(group) = rest.strip_prefix('{') {
            // Members at depth 0 of the braces.
            let (mut depth, mut member) = (0, String::new());
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.push(word(&member));
                        member.clear();
                        continue;
                    }
                    _ => {}
                }
                member.push(c);
            }
            out.push(word(&member));
        } else {
            let end = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':'))
                .unwrap_or(rest.len());
            out.push(word(&rest[..end]));
        }
    }
    out.retain(|p| !p.is_empty() && p[0] != "self");
    out
}

/// The file a path leads to: the longest prefix that is a file or a folder's `mod.rs`.
fn file_of(sources: &Sources, path: &[String]) -> String {
    for n in (1..=path.len()).rev() {
        let stem = path[..n].join("/");
        for candidate in [format!("{stem}.rs"), format!("{stem}/mod.rs")] {
            if sources.contains_key(&candidate) {
                return candidate;
            }
        }
    }
    path.join("/")
}

/// One reference from a file of one unit into another unit.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Arrow {
    from_file: String,
    from: String,
    to_file: String,
    to: String,
}

/// Every reference between two top-level units. The binary (`cli/`) names
/// the library `perch::`; everything else `crate::`.
fn arrows(sources: &Sources, binary: Option<&str>) -> BTreeSet<Arrow> {
    let mut out = BTreeSet::new();
    for (file, text) in sources {
        let from = unit_of(file);
        let root = if Some(from.as_str()) == binary {
            "perch"
        } else {
            "crate"
        };
        for path in paths_named(&code_of(text), root) {
            let to = path[0].clone();
            let to_file = file_of(sources, &path);
            if to != from && (sources.contains_key(&to_file) || root == "crate") {
                out.insert(Arrow {
                    from_file: file.clone(),
                    from: from.clone(),
                    to_file,
                    to,
                });
            }
        }
    }
    out
}

/// Two units that use each other, each named by a file that does.
fn circles(arrows: &BTreeSet<Arrow>) -> Vec<String> {
    let mut seen = BTreeSet::new();
    let mut out = vec![];
    for a in arrows {
        if a.from >= a.to || seen.contains(&(&a.from, &a.to)) {
            continue;
        }
        if let Some(back) = arrows.iter().find(|b| b.from == a.to && b.to == a.from) {
            seen.insert((&a.from, &a.to));
            out.push(format!(
                "a circle between {} and {}: {} uses {}, and {} uses {}",
                a.from, a.to, a.from_file, a.to_file, back.from_file, back.to_file
            ));
        }
    }
    out
}

/// The README's floors: folder (without its slash) → floor.
fn floors(readme: &str) -> BTreeMap<String, usize> {
    readme
        .lines()
        .filter_map(|l| {
            let cols: Vec<&str> = l.split('|').map(str::trim).collect();
            let floor = cols.get(1)?.parse::<usize>().ok()?;
            let folder = cols.get(2)?.strip_prefix('`')?.strip_suffix("/`")?;
            Some((folder.to_string(), floor))
        })
        .collect()
}

/// Everything wrong with gen/src's floors, one line each.
fn floor_problems(sources: &Sources, floors: &BTreeMap<String, usize>) -> Vec<String> {
    let mut problems = vec![];
    let units: BTreeSet<String> = sources.keys().map(|f| unit_of(f)).collect();
    for unit in &units {
        if unit != "lib" && !floors.contains_key(unit) {
            problems.push(format!(
                "gen/src/{unit} is in no floor of the README's table"
            ));
        }
    }
    let all = arrows(sources, Some("cli"));
    for a in &all {
        let (Some(&from), Some(&to)) = (floors.get(&a.from), floors.get(&a.to)) else {
            continue;
        };
        if to >= from {
            problems.push(format!(
                "an arrow pointing up: {} (floor {from}) uses {} (floor {to})",
                a.from_file, a.to_file
            ));
        }
    }
    problems.extend(circles(&all));
    problems
}

/// Programs started outside the one runner: `Command::new` anywhere but
/// `base/tools.rs`.
fn programs_started_elsewhere(sources: &Sources) -> Vec<String> {
    sources
        .iter()
        .filter(|(file, _)| file.as_str() != "base/tools.rs")
        .filter(|(_, text)| code_of(text).contains("Command::new("))
        .map(|(file, _)| {
            format!("{file} starts a program itself (Command::new), not through base/tools.rs")
        })
        .collect()
}

/// A module path written out in an expression instead of a `use` at the top.
fn paths_in_expressions(sources: &Sources) -> Vec<String> {
    let mut out = vec![];
    for (file, text) in sources {
        let root = if unit_of(file) == "cli" {
            "perch::"
        } else {
            "crate::"
        };
        for (n, line) in code_of(text).lines().enumerate() {
            let l = line.trim_start();
            let is_use = l.starts_with("use ") || l.starts_with("pub use ");
            if !is_use && l.contains(root) {
                out.push(format!("{file}:{}: {}", n + 1, l.trim()));
            }
        }
    }
    out
}

fn gen_sources() -> Sources {
    read_sources(&crate_src("gen"))
}

fn readme_floors() -> BTreeMap<String, usize> {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
            .unwrap();
    floors(&readme)
}

#[test]
fn gen_src_stands_in_the_readme_floors_with_every_arrow_pointing_down() {
    let sources = gen_sources();
    let floors = readme_floors();
    assert_eq!(
        floors.len(),
        9,
        "the README's table has nine floors: {floors:?}"
    );
    let units: BTreeSet<String> = sources.keys().map(|f| unit_of(f)).collect();
    assert!(
        units.len() <= 12,
        "{} top-level units: {units:?}",
        units.len()
    );
    let problems = floor_problems(&sources, &floors);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // The crate root only declares the floors.
    let lib = code_of(&sources["lib.rs"]);
    let declared: Vec<&str> = lib.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(
        declared.iter().all(|l| l.starts_with("pub mod ")),
        "lib.rs holds more than its modules: {declared:?}"
    );
    assert_eq!(
        declared.len(),
        units.len() - 2,
        "lib.rs declares every floor but the binary"
    );
    // The arrows were read: the commands reach down into every floor below.
    let all = arrows(&sources, Some("cli"));
    let from_commands: BTreeSet<&str> = all
        .iter()
        .filter(|a| a.from == "commands")
        .map(|a| a.to.as_str())
        .collect();
    assert_eq!(from_commands.len(), 7, "{from_commands:?}");
}

#[test]
fn an_arrow_pointing_up_and_a_circle_are_named_by_their_files() {
    let floors = readme_floors();
    let mut up = gen_sources();
    up.get_mut("bench/plot.rs")
        .unwrap()
        .insert_str(0, "use crate::fpga::family::Family;\n");
    let problems = floor_problems(&up, &floors);
    assert_eq!(
        problems,
        ["an arrow pointing up: bench/plot.rs (floor 2) uses fpga/family.rs (floor 3)"],
    );
    // flows already uses boards: boards using flows back closes a circle.
    let mut circle = gen_sources();
    circle
        .get_mut("boards/design.rs")
        .unwrap()
        .insert_str(0, "use crate::flows::Flow;\n");
    let problems = floor_problems(&circle, &floors);
    assert_eq!(problems.len(), 2, "{problems:#?}");
    assert_eq!(
        problems[0],
        "an arrow pointing up: boards/design.rs (floor 5) uses flows/mod.rs (floor 6)"
    );
    assert!(
        problems[1].starts_with(
            "a circle between boards and flows: boards/design.rs uses flows/mod.rs, and flows/"
        ),
        "{}",
        problems[1]
    );
    // A folder the table does not name.
    let mut unnamed = gen_sources();
    unnamed.insert("extra.rs".into(), String::new());
    assert_eq!(
        floor_problems(&unnamed, &floors),
        ["gen/src/extra is in no floor of the README's table"]
    );
}

#[test]
fn hdl_and_sim_keep_no_circle_and_a_circle_in_them_is_named() {
    for name in ["hdl", "sim"] {
        let sources = read_sources(&crate_src(name));
        let all = arrows(&sources, None);
        assert!(all.len() > 10, "{name}: {} arrows read", all.len());
        let found = circles(&all);
        assert!(found.is_empty(), "{name}: {}", found.join("\n"));
    }
    // The twin: sim's model using its harness, which drives the model.
    let mut twin = read_sources(&crate_src("sim"));
    let (model_file, harness_file) = ("model/mod.rs", "harness/mod.rs");
    assert!(twin.contains_key(model_file) && twin.contains_key(harness_file));
    twin.get_mut(model_file)
        .unwrap()
        .insert_str(0, "use crate::harness::run;\n");
    twin.get_mut(harness_file)
        .unwrap()
        .insert_str(0, "use crate::model::process_frame;\n");
    let found = circles(&arrows(&twin, None));
    assert_eq!(found.len(), 1, "{found:#?}");
    assert!(
        found[0].starts_with("a circle between harness and model"),
        "{}",
        found[0]
    );
}

#[test]
fn every_program_starts_through_base_tools() {
    let sources = gen_sources();
    assert!(code_of(&sources["base/tools.rs"]).contains("Command::new("));
    let elsewhere = programs_started_elsewhere(&sources);
    assert!(elsewhere.is_empty(), "{}", elsewhere.join("\n"));
    let mut twin = sources.clone();
    twin.get_mut("verify/netlist.rs")
        .unwrap()
        .push_str("\nfn sneak() { let _ = std::process::Command::new(\"yosys\"); }\n");
    assert_eq!(
        programs_started_elsewhere(&twin),
        ["verify/netlist.rs starts a program itself (Command::new), not through base/tools.rs"]
    );
}

#[test]
fn no_module_path_is_written_out_in_an_expression() {
    let sources = gen_sources();
    let found = paths_in_expressions(&sources);
    assert!(found.is_empty(), "{}", found.join("\n"));
    let mut twin = sources.clone();
    twin.get_mut("flows/project.rs")
        .unwrap()
        .push_str("\nfn sneak() { let _ = crate::base::tools::built; }\n");
    let found = paths_in_expressions(&twin);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].starts_with("flows/project.rs:"), "{}", found[0]);
}
