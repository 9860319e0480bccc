//! yosys synthesizes the emitted Verilog for Spartan-6 with no latch and no
//! combinational loop (`check -assert`), one RAMB16 per pipeline slice (two
//! angles), a DSP for each scan lane's chord weight and no other, and the
//! default design fits the XC6SLX45 with a fifth of
//! its LUTs and flip-flops free; so does the design with PID yaw control.

use crate::common;
use common::perch;

/// `perch report` with `args`: its printout and a reader of its table's rows.
fn report(args: &[&str]) -> (String, impl Fn(&str) -> u64) {
    let mut all = vec!["report"];
    all.extend_from_slice(args);
    let out = perch(&all);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "perch report failed: {err}");
    let table = text.clone();
    let row = move |name: &str| -> u64 {
        let line = table
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")))
            .unwrap_or_else(|| panic!("no {name} row:\n{table}"));
        line.split('|').nth(2).unwrap().trim().parse().unwrap()
    };
    (text, row)
}

#[test]
fn the_pid_controller_with_the_static_threshold_fits_without_a_histogram() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("pid.toml");
    std::fs::write(
        &cfg,
        "[yaw]\ncontroller = \"pid\"\n[binarize]\nmode = \"static\"\n",
    )
    .unwrap();
    let (text, row) = report(&["--config", cfg.to_str().unwrap()]);
    assert_eq!(row("DSP48A1"), 2, "{text}");
    // Otsu's histogram is never written in static mode: synthesis removes it.
    assert_eq!(row("RAMB8BWER"), 0, "{text}");
    assert_eq!(row("RAMB16BWER"), 101, "{text}");
    assert!(row("flip-flops") * 5 < 54_576 * 4, "{text}");
    assert!(row("LUTs (LUT1..LUT6)") * 5 < 27_288 * 4, "{text}");
    // No lens, no second synthesis and no lens table.
    assert!(!text.contains(LENS_SHARE), "{text}");
    println!("{text}");
}

/// The heading of `perch report`'s table of the lens's share.
const LENS_SHARE: &str = "The lens's share";

/// With a `[lens]` (the small Otsu chip through the fisheye, 8 px grid: a
/// full frame adds nothing here but time), `perch report` synthesizes the
/// same configuration without the lens too, and tables both and the
/// difference; the "with it" column is the report's own table.
#[test]
fn a_report_with_a_lens_tables_its_share() {
    use perch_sim::lensed::with_wide_lens;
    let dir = tempfile::tempdir().unwrap();
    let mut p = with_wide_lens(&perch_sim::configs::chip_otsu_64x48(), "fisheye", 8);
    // The board's clock and XCLK (a reduced configuration's are not the Atlys's).
    p.camera.xclk_hz = 24_000_000;
    let cfg = dir.path().join("otsu-fisheye.toml");
    std::fs::write(&cfg, common::board_toml(&p)).unwrap();
    let (text, row) = report(&["--config", cfg.to_str().unwrap()]);
    let share = text
        .split(LENS_SHARE)
        .nth(1)
        .unwrap_or_else(|| panic!("no lens table:\n{text}"));
    // | resource | without | with | adds |, read as numbers.
    let cells = |name: &str| -> [f64; 3] {
        let line = share
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")))
            .unwrap_or_else(|| panic!("no {name} row:\n{share}"));
        let v: Vec<f64> = line
            .split('|')
            .skip(2)
            .take(3)
            .map(|c| c.trim().parse().unwrap())
            .collect();
        [v[0], v[1], v[2]]
    };
    let rows = [
        ("LUTs", "LUTs (LUT1..LUT6)"),
        ("flip-flops", "flip-flops"),
        ("DSP48A1", "DSP48A1"),
    ];
    for (name, main) in rows {
        let [without, with, adds] = cells(name);
        assert_eq!(with, row(main) as f64, "{name}: {text}");
        assert_eq!(with - without, adds, "{name}: {text}");
        assert!(adds > 0.0, "{name}: the lens adds nothing? {text}");
    }
    // The marks' four products: two for the side of the line, two squares
    // for the valid circle.
    assert_eq!(cells("DSP48A1")[2], 4.0, "{text}");
    let [without, with, adds] = cells("block RAM (18 Kb equivalents)");
    assert!(adds > 0.0 && with - without == adds, "{text}");
    println!("{text}");
}

#[test]
fn yosys_synthesizes_the_chip_for_xc6s() {
    let (text, row) = report(&[]);
    // 101 Hough banks, and Otsu's histogram (256 x 19) in a RAMB8BWER.
    assert_eq!(row("RAMB16BWER"), 101, "{text}");
    assert_eq!(row("RAMB8BWER"), 1, "{text}");
    // The two scan lanes' chord weights (issue 24), one multiplier each.
    assert_eq!(row("DSP48A1"), 2, "{text}");
    assert!(row("flip-flops") * 5 < 54_576 * 4, "{text}");
    assert!(row("LUTs (LUT1..LUT6)") * 5 < 27_288 * 4, "{text}");
    // The estimate `perch gen` checks is within 5 % of the synthesized count.
    let est = text
        .lines()
        .find_map(|l| l.strip_prefix("The estimate `perch gen` checks: "))
        .unwrap_or_else(|| panic!("no estimate line:\n{text}"));
    let est_luts: u64 = est.split(' ').next().unwrap().parse().unwrap();
    let luts = row("LUTs (LUT1..LUT6)");
    assert!(
        est_luts.abs_diff(luts) * 20 <= luts,
        "estimate {est_luts} vs {luts} LUTs"
    );
    // docs/figures.md's table and path depth are this run's, row by row.
    let doc = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/figures.md"),
    )
    .unwrap();
    let wrong = doc_mismatches(&doc, &text);
    assert!(wrong.is_empty(), "docs/figures.md:\n{}", wrong.join("\n"));
    println!("{text}");
}

/// Where docs/figures.md's resource table (the first table after its
/// `## Resources` heading) and its path depth ("N cells deep at the
/// default") differ from `perch report`'s printout, one line each.
fn doc_mismatches(doc: &str, report: &str) -> Vec<String> {
    let section = doc
        .split("## Resources")
        .nth(1)
        .expect("docs/figures.md has a Resources section");
    let number = |s: &str| s.trim().replace(',', "");
    let doc_rows: Vec<(String, String, String)> = section
        .lines()
        .skip_while(|l| !l.starts_with("| resource |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let c: Vec<&str> = l.split('|').collect();
            (c[1].trim().to_string(), number(c[2]), number(c[4]))
        })
        .collect();
    let mut wrong = vec![];
    if doc_rows.len() != 6 {
        wrong.push(format!(
            "{} rows in the resource table, not 6",
            doc_rows.len()
        ));
    }
    for (name, used, share) in &doc_rows {
        let Some(line) = report
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")))
        else {
            wrong.push(format!("the report has no row `{name}`"));
            continue;
        };
        let c: Vec<&str> = line.split('|').collect();
        if (number(c[2]), number(c[4])) != (used.clone(), share.clone()) {
            wrong.push(format!(
                "`{name}`: the docs say {used} ({share} %), the report {} ({} %)",
                c[2].trim(),
                c[4].trim()
            ));
        }
    }
    let depth = |text: &str, after: &str| -> Option<String> {
        let at = text.find(after)? + after.len();
        Some(text[at..].split_whitespace().next()?.to_string())
    };
    let doc_depth = section
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .split(" cells deep at the default")
        .next()
        .and_then(|s| s.rsplit(' ').next().map(str::to_string));
    let report_depth = depth(report, "Longest register-to-register path: ");
    if doc_depth.is_none() || doc_depth != report_depth {
        wrong.push(format!(
            "the longest path: the docs say {doc_depth:?} cells deep, the report {report_depth:?}"
        ));
    }
    wrong
}

/// The twin: a report one LUT and one cell apart from the docs is named on
/// both counts.
#[test]
fn a_report_that_differs_from_the_docs_is_named() {
    let doc = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/figures.md"),
    )
    .unwrap();
    let section = doc.split("## Resources").nth(1).unwrap();
    let table: String = section
        .lines()
        .skip_while(|l| !l.starts_with("| resource |"))
        .take_while(|l| l.starts_with('|'))
        .map(|l| format!("{}\n", l.replace(',', "")))
        .collect();
    let depth = section
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .split(" cells deep at the default")
        .next()
        .unwrap()
        .rsplit(' ')
        .next()
        .unwrap()
        .to_string();
    let same = format!("{table}\nLongest register-to-register path: {depth} cells deep (...)\n");
    assert_eq!(doc_mismatches(&doc, &same), Vec::<String>::new());
    let luts_line = table.lines().find(|l| l.starts_with("| LUTs")).unwrap();
    let luts: u64 = luts_line.split('|').nth(2).unwrap().trim().parse().unwrap();
    let off = same
        .replace(&format!("| {luts} |"), &format!("| {} |", luts + 1))
        .replace(
            &format!("path: {depth} cells"),
            &format!("path: {} cells", depth.parse::<u64>().unwrap() + 1),
        );
    let wrong = doc_mismatches(&doc, &off);
    assert_eq!(wrong.len(), 2, "{wrong:#?}");
    assert!(
        wrong[0].starts_with("`LUTs (LUT1..LUT6)`: the docs say"),
        "{}",
        wrong[0]
    );
    assert!(wrong[1].starts_with("the longest path"), "{}", wrong[1]);
}
