//! The parameter reference (`perch config --markdown`, committed as
//! `docs/parameters.md`), written from the schema: the keys and their doc
//! comments from the structs in `hdl/src/params/` that a configuration
//! deserializes into, the defaults (or a configuration's values) from
//! `Params`, and each key's limits as `Params::validate` words them when it
//! is given a value outside them, the other keys as they are.
//!
//! Reading the Rust source for the doc comments keeps one declaration of
//! what a key means: the comment a reader of the hardware sees.

use perch_hdl::Params;
use toml::Value;

/// The schema's source: the structs and their doc comments.
const SOURCES: [&str; 3] = [
    include_str!("../../../hdl/src/params/mod.rs"),
    include_str!("../../../hdl/src/params/camera.rs"),
    include_str!("../../../hdl/src/params/lens.rs"),
];

/// A field of a schema struct.
#[derive(Debug)]
struct Field {
    name: String,
    ty: String,
    doc: String,
}

/// Every `pub struct` of `src`, with its public fields and their doc comments.
fn structs(src: &str) -> Vec<(String, Vec<Field>)> {
    let mut out = vec![];
    let mut open: Option<(String, Vec<Field>)> = None;
    let mut doc = String::new();
    for line in src.lines().map(str::trim) {
        if let Some(name) = line.strip_prefix("pub struct ") {
            open = Some((name.trim_end_matches('{').trim().to_string(), vec![]));
            doc.clear();
        } else if let Some((_, fields)) = open.as_mut() {
            if line == "}" {
                out.extend(open.take());
            } else if let Some(d) = line.strip_prefix("///") {
                doc = format!("{doc} {}", d.trim()).trim().to_string();
            } else if let Some((name, ty)) =
                line.strip_prefix("pub ").and_then(|f| f.split_once(':'))
            {
                fields.push(Field {
                    name: name.trim().to_string(),
                    ty: ty.trim().trim_end_matches(',').to_string(),
                    doc: std::mem::take(&mut doc),
                });
            }
        }
    }
    out
}

/// A value as the table shows it.
fn shown(v: &Value) -> String {
    match v {
        Value::String(s) => format!("`{s}`"),
        Value::Array(a) => format!("{} entries", a.len()),
        other => other.to_string(),
    }
}

/// The values a key of value `v` is tried with, to make validation state
/// its limits.
fn probes(v: &Value) -> Vec<Value> {
    match v {
        Value::Integer(i) => [0, u32::MAX as i64, i + 1, (i - 1).max(0)]
            .map(Value::Integer)
            .to_vec(),
        Value::Float(_) => [-1e9, 1e9, 0.0].map(Value::Float).to_vec(),
        Value::String(_) => vec![Value::String("?".into())],
        // A table one entry too long for the hardware.
        Value::Array(a) => a
            .first()
            .map_or(vec![], |e| vec![Value::Array(vec![e.clone(); 256])]),
        _ => vec![],
    }
}

/// A pinhole lens (a 90° view across 640 pixels, mild barrel), which the
/// lens's keys are probed on.
fn example_lens() -> perch_hdl::LensParams {
    perch_hdl::LensParams {
        model: perch_hdl::LensModel::Pinhole,
        fx: 320.0,
        fy: 320.0,
        cx: 319.5,
        cy: 239.5,
        dist: vec![-0.1, 0.01, 0.0, 0.0, 0.0],
        grid_px: 16,
    }
}

/// What validation says of `section.key` set to values outside its limits
/// (with the other keys of `base`), each statement once.
fn limits(base: &Value, section: &str, key: &str) -> String {
    let full = format!("{section}.{key}");
    let mut said: Vec<String> = vec![];
    if base[section][key].is_bool() {
        return "`true` or `false`".into();
    }
    // The lens's numbers are checked only with a lens: they are probed on
    // a pinhole lens (the example in docs/parameters.md's note).
    let mut base = base.clone();
    if section == "lens" && key != "model" {
        base["lens"] = Value::try_from(example_lens()).expect("LensParams serializes");
    }
    for probe in probes(&base[section][key]) {
        let mut table = base.clone();
        table[section][key] = probe;
        let message = match Params::from_toml(&toml::to_string(&table).unwrap_or_default()) {
            Err(perch_hdl::params::ConfigError::Invalid { key, message }) if key == full => message,
            Err(perch_hdl::params::ConfigError::Parse(m)) if m.contains("unknown variant") => {
                let expected = m.split("expected ").nth(1).unwrap_or(&m).trim();
                let expected = expected.strip_prefix("one of ").unwrap_or(expected);
                format!("one of {expected}")
            }
            _ => continue,
        };
        let message = match message.rsplit_once(", got ") {
            Some((head, _)) => head.to_string(),
            None => message,
        };
        if !said.contains(&message) {
            said.push(message);
        }
    }
    said.join("; ")
}

/// The parameter reference for `p` (its values in the default column).
pub fn markdown(p: &Params) -> String {
    let schema: Vec<(String, Vec<Field>)> = SOURCES.iter().flat_map(|s| structs(s)).collect();
    let fields_of = |ty: &str| schema.iter().find(|(n, _)| n == ty).map(|(_, f)| f);
    let values = Value::try_from(p).expect("Params serializes");
    let mut out = String::from(
        "# perch: the parameters\n\n\
         Written by `perch config --markdown` from the schema (`hdl/src/params/`:\n\
         each key's doc comment) and its validation (the limits are what\n\
         `perch` says of a value outside them, the other keys at their\n\
         defaults); `gen/tests/cli.rs` fails when this file is stale. A\n\
         configuration file (`--config`) may set any subset; unknown keys are\n\
         refused, and every refusal names the key, the value and the limit.\n\n\
         | key | default | meaning | limits |\n|---|---|---|---|\n",
    );
    for section in fields_of("Params").expect("the Params struct") {
        let fields = fields_of(&section.ty).expect("a section's struct");
        for field in fields {
            let key = format!("`{}.{}`", section.name, field.name);
            let value = shown(&values[section.name.as_str()][field.name.as_str()]);
            let limit = limits(&values, &section.name, &field.name);
            out += &format!("| {key} | {value} | {} | {limit} |\n", field.doc);
        }
    }
    let derived = p.to_toml();
    let derived = derived
        .lines()
        .find_map(|l| l.strip_prefix("# derived: "))
        .unwrap_or("");
    out + &format!("\nDerived (not settable; `perch config` prints them): {derived}.\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_has_its_doc_comment_and_the_limits_are_validations() {
        let doc = markdown(&Params::default());
        let rows: Vec<&str> = doc.lines().filter(|l| l.starts_with("| `")).collect();
        // Every key of the defaults' TOML is a row, and no other.
        let values = Value::try_from(Params::default()).unwrap();
        let keys: usize = values
            .as_table()
            .unwrap()
            .values()
            .map(|s| s.as_table().unwrap().len())
            .sum();
        assert_eq!(rows.len(), keys, "{doc}");
        for row in &rows {
            let cells: Vec<&str> = row.split(" | ").collect();
            assert!(cells[2].len() > 8, "a key without its doc comment: {row}");
        }
        let row = |k: &str| {
            *rows
                .iter()
                .find(|r| r.starts_with(&format!("| `{k}` |")))
                .unwrap()
        };
        assert!(
            row("frame.width").contains("| 640 |"),
            "{}",
            row("frame.width")
        );
        assert!(
            row("frame.width").contains("must be in 16..="),
            "{}",
            row("frame.width")
        );
        assert!(
            row("frame.width").contains("must be even"),
            "{}",
            row("frame.width")
        );
        assert!(
            row("binarize.mode").contains("`otsu`"),
            "{}",
            row("binarize.mode")
        );
        assert!(
            row("binarize.mode").contains("one of"),
            "{}",
            row("binarize.mode")
        );
    }
}

/// `params` with the `[lens]` of OpenCV's calibration `file`, validated.
pub fn with_opencv_lens(
    mut params: Params,
    file: &std::path::Path,
    fisheye: bool,
) -> anyhow::Result<Params> {
    use anyhow::Context;
    let text = std::fs::read_to_string(file)
        .with_context(|| format!("cannot read the calibration {}", file.display()))?;
    params.lens = crate::base::opencv::lens_from_yaml(&text, fisheye, &params)
        .with_context(|| format!("the calibration {}", file.display()))?;
    params
        .validate()
        .with_context(|| format!("the lens of the calibration {}", file.display()))?;
    Ok(params)
}

/// `perch config`: the configuration as TOML (the defaults, or the file
/// after validation), or with `reference` every key, its value, its
/// meaning and its limits as Markdown (docs/parameters.md).
pub fn text(params: &Params, reference: bool) -> String {
    if reference {
        markdown(params)
    } else {
        params.to_toml()
    }
}
