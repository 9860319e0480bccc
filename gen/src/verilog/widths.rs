//! Operand widths in rust-hdl's Verilog made explicit, so that Verilator's
//! `-Wall` finds nothing to say and every operation is evaluated at the width
//! rust-hdl's own simulation uses.
//!
//! rust-hdl writes integer literals 32 bits wide (`x + 32'h1`) and
//! `bit_cast::<N, M>` as a mask (`((x) & N'hff..)`). Verilog then widens the
//! surrounding operations to the widest operand, which rust-hdl's typed
//! `Bits<N>` arithmetic never does: a `bit_cast` of a 16-bit difference to 32
//! bits zero-extends the 16-bit result in rust-hdl, but sign-extends it (a
//! 32-bit subtraction) in Verilog. The rewrite, per statement:
//!   * a literal beside an operand of width W becomes W bits wide (when its
//!     value fits), as does a literal assigned to a W-bit target;
//!   * `(e) & N'h<N ones>` (a cast) becomes `e` when e is N bits, `{K'h0, e}`
//!     when it is narrower (e evaluated at its own width), and `e[N-1:0]` or a
//!     truncating function when it is wider.
//! A statement the parser does not understand is left as it is and counted:
//! `emit` reports the count and the suite requires zero
//! (`gen/tests/generate.rs`), so a construct the rewriter does not know
//! cannot slip through unnoticed. Structural lines (`begin`, `end`,
//! `case (x)`, case labels, `always @(...)`) have no operands to rewrite.

use super::reader::expr::{print, print_statement, statement, Expr, Statement};
use super::reader::{declaration, localparam_name, structural, uses, Kind};
use std::collections::{BTreeSet, HashMap};

fn lit(width: u32, value: u128) -> Expr {
    Expr::Lit(Some(width), value, format!("{width}'h{value:x}"))
}

/// Declared widths of one module: signals, memories (element width), localparams.
struct Scope {
    widths: HashMap<String, u32>,
    /// Truncating functions the rewrite needs: (from width, to width).
    truncations: BTreeSet<(u32, u32)>,
}

impl Scope {
    /// The self-determined width of `e` (None: unknown, or an unsized literal).
    fn width(&self, e: &Expr) -> Option<u32> {
        match e {
            Expr::Id(n) => self.widths.get(n).copied(),
            Expr::Lit(w, _, _) => *w,
            Expr::Index(a, _) => match &**a {
                Expr::Id(n) if n == "mem" || n.ends_with("$mem") => self.widths.get(n).copied(),
                _ => Some(1),
            },
            Expr::Unary(op, a) => match op.as_str() {
                "~" | "-" => self.width(a),
                _ => Some(1),
            },
            Expr::Binary(op, a, b) => match op.as_str() {
                "+" | "-" | "*" | "&" | "|" | "^" => Some(self.width(a)?.max(self.width(b)?)),
                "<<" | ">>" | ">>>" | "<<<" => self.width(a),
                _ => Some(1),
            },
            Expr::Ternary(_, a, b) => Some(self.width(a)?.max(self.width(b)?)),
            Expr::Paren(a) => self.width(a),
            Expr::Concat(v) => v.iter().map(|x| self.width(x)).sum(),
        }
    }

    /// `e` rewritten; `want`: the width its context gives it, if known.
    fn fix(&mut self, e: Expr, want: Option<u32>) -> Expr {
        match e {
            Expr::Lit(w, v, t) => match want {
                Some(n) if Some(n) != w && (n >= 128 || v < 1u128 << n) => lit(n, v),
                _ => Expr::Lit(w, v, t),
            },
            Expr::Binary(op, a, b) if op == "&" && is_cast_mask(&b) => {
                let Expr::Lit(Some(n), _, _) = *b else {
                    unreachable!()
                };
                let inner = self.fix(strip_paren(*a), None);
                self.cast(inner, n)
            }
            Expr::Binary(op, a, b) => {
                let (a, b) = (*a, *b);
                match op.as_str() {
                    "<<" | ">>" | ">>>" | "<<<" => {
                        let a = self.fix(a, want);
                        let b = self.fix(b, None);
                        Expr::Binary(op, Box::new(a), Box::new(b))
                    }
                    "&&" | "||" => {
                        let (a, b) = (self.fix(a, None), self.fix(b, None));
                        Expr::Binary(op, Box::new(a), Box::new(b))
                    }
                    _ => {
                        // Both sides at the width of the sized one (or the context's).
                        let arith = matches!(op.as_str(), "+" | "-" | "*" | "&" | "|" | "^");
                        let (wa, wb) = (self.sized(&a), self.sized(&b));
                        let w = match (wa, wb) {
                            (Some(x), Some(y)) => Some(x.max(y)),
                            (Some(x), None) | (None, Some(x)) => Some(x),
                            (None, None) => None,
                        };
                        let w = if arith { want.or(w) } else { w };
                        let (a, b) = (self.fix(a, w), self.fix(b, w));
                        Expr::Binary(op, Box::new(a), Box::new(b))
                    }
                }
            }
            Expr::Unary(op, a) => {
                let w = if op == "~" || op == "-" { want } else { None };
                Expr::Unary(op, Box::new(self.fix(*a, w)))
            }
            Expr::Ternary(c, a, b) => {
                let c = self.fix(*c, None);
                let (a, b) = (self.fix(*a, want), self.fix(*b, want));
                Expr::Ternary(Box::new(c), Box::new(a), Box::new(b))
            }
            Expr::Paren(a) => match self.fix(*a, want) {
                inner @ (Expr::Id(_)
                | Expr::Lit(..)
                | Expr::Concat(_)
                | Expr::Index(..)
                | Expr::Paren(_)) => inner,
                inner => Expr::Paren(Box::new(inner)),
            },
            Expr::Index(a, i) => Expr::Index(a, Box::new(self.fix(*i, None))),
            other => other,
        }
    }

    /// The width of `e` from its signals alone (literals adapt to them);
    /// None when only literals decide it, or a width is unknown.
    fn sized(&self, e: &Expr) -> Option<u32> {
        let max = |a: Option<u32>, b: Option<u32>| match (a, b) {
            (Some(x), Some(y)) => Some(x.max(y)),
            (x, None) | (None, x) => x,
        };
        match e {
            Expr::Lit(..) => None,
            Expr::Binary(op, a, b) if matches!(op.as_str(), "+" | "-" | "*" | "&" | "|" | "^") => {
                max(self.sized(a), self.sized(b))
            }
            Expr::Binary(op, a, _) if matches!(op.as_str(), "<<" | ">>" | ">>>" | "<<<") => {
                self.sized(a)
            }
            Expr::Ternary(_, a, b) => max(self.sized(a), self.sized(b)),
            Expr::Paren(a) => self.sized(a),
            Expr::Unary(op, a) if op == "~" || op == "-" => self.sized(a),
            _ => self.width(e),
        }
    }

    /// `e` as an n-bit value, evaluated at its own width (rust-hdl's bit_cast).
    fn cast(&mut self, e: Expr, n: u32) -> Expr {
        let Some(w) = self.width(&e) else {
            // Unknown width: keep the mask.
            return Expr::Paren(Box::new(Expr::Binary(
                "&".into(),
                Box::new(Expr::Paren(Box::new(e))),
                Box::new(lit(
                    n,
                    if n >= 128 {
                        u128::MAX
                    } else {
                        (1u128 << n) - 1
                    },
                )),
            )));
        };
        if w == n {
            return paren_if_needed(e);
        }
        if w < n {
            return Expr::Concat(vec![lit(n - w, 0), e]);
        }
        self.truncations.insert((w, n));
        Expr::Id(format!("perch_trunc_{w}_{n}({})", print(&e)))
    }
}

fn strip_paren(e: Expr) -> Expr {
    match e {
        Expr::Paren(a) => strip_paren(*a),
        other => other,
    }
}

fn paren_if_needed(e: Expr) -> Expr {
    match e {
        Expr::Binary(..) | Expr::Ternary(..) | Expr::Unary(..) => Expr::Paren(Box::new(e)),
        other => other,
    }
}

/// `N'h<N ones>`: rust-hdl's bit_cast mask.
fn is_cast_mask(e: &Expr) -> bool {
    matches!(e, Expr::Lit(Some(n), v, _) if *n > 0 && *n <= 128
        && (*n == 128 && *v == u128::MAX || *n < 128 && *v == (1u128 << n) - 1))
}

/// One statement line rewritten, or None to keep it.
fn rewrite_line(scope: &mut Scope, line: &str) -> Option<String> {
    let indent = &line[..line.len() - line.trim_start().len()];
    let fixed = match statement(line.trim())? {
        Statement::If { head, cond } => Statement::If {
            head,
            cond: scope.fix(cond, None),
        },
        Statement::Assign {
            prefix,
            target,
            op,
            value,
        } => {
            let want = scope.width(&target);
            Statement::Assign {
                value: scope.fix(value, want),
                prefix,
                target,
                op,
            }
        }
    };
    Some(format!("{indent}{}", print_statement(&fixed)))
}

/// Outputs of a child block the module never reads (observation ports for
/// the simulations, FIFO status flags, the last FIHT2 unit's hand-over):
/// their declarations are marked for Verilator's UNUSEDSIGNAL check. A wire
/// named only in its declaration and in one port connection is such an output.
pub fn mark_unread_outputs(text: &str) -> String {
    let count = |name: &str| uses(text, name);
    let mut out = vec![];
    for line in text.lines() {
        let unread = declaration(line).is_some_and(|d| {
            d.kind == Kind::Wire
                && d.name.contains('$')
                && count(&d.name) == 2
                && text.contains(&format!("({})", d.name))
        });
        if unread {
            out.push("    // verilator lint_off UNUSEDSIGNAL".to_string());
            out.push(line.to_string());
            out.push("    // verilator lint_on UNUSEDSIGNAL".to_string());
        } else {
            out.push(line.to_string());
        }
    }
    out.join("\n") + "\n"
}

/// The module without the `localparam`s it never uses (rust-hdl declares
/// every value of an enum).
pub fn drop_unused_localparams(text: &str) -> String {
    let uses = |name: &str| uses(text, name);
    text.lines()
        .filter(|line| localparam_name(line).is_none_or(|name| uses(name) > 1))
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// One module's text with explicit widths (see the module comment), and the
/// statements the rewriter had to leave as they were.
pub fn normalize_module(text: &str) -> (String, Vec<String>) {
    let mut scope = Scope {
        widths: HashMap::new(),
        truncations: BTreeSet::new(),
    };
    for line in text.lines() {
        if let Some(d) = declaration(line) {
            scope.widths.insert(d.name, d.width);
        }
    }
    let mut out: Vec<String> = vec![];
    let mut left: Vec<String> = vec![];
    let mut in_statements = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with("always") || t.starts_with("initial") {
            in_statements = true;
        }
        let is_statement = in_statements && !t.starts_with("//") && declaration(line).is_none();
        let fixed = if is_statement {
            rewrite_line(&mut scope, line)
        } else {
            None
        };
        if is_statement && fixed.is_none() && !structural(t) {
            left.push(t.to_string());
        }
        out.push(fixed.unwrap_or_else(|| line.to_string()));
    }
    if !scope.truncations.is_empty() {
        // Verilog-2001 cannot slice an expression: a function takes it at its own width.
        let funcs: Vec<String> = scope
            .truncations
            .iter()
            .map(|(w, n)| {
                format!(
                    "    // The low {n} of {w} bits (rust-hdl's bit_cast to a narrower width).\n    // Inlined into the block's one process, its result variable looks like a\n    // loop to Verilator (UNOPTFLAT; there is none in the logic: yosys\n    // check -assert).\n    // verilator lint_off UNOPTFLAT\n    function [{}:0] perch_trunc_{w}_{n};\n        // verilator lint_off UNUSEDSIGNAL\n        input [{}:0] v;\n        // verilator lint_on UNUSEDSIGNAL\n        perch_trunc_{w}_{n} = v[{}:0];\n    endfunction\n    // verilator lint_on UNOPTFLAT\n",
                    n - 1,
                    w - 1,
                    n - 1
                )
            })
            .collect();
        if let Some(at) = out.iter().position(|l| l.trim() == "// Update code") {
            out.insert(at, funcs.join(""));
        } else if let Some(at) = out.iter().position(|l| l.trim() == "endmodule") {
            out.insert(at, funcs.join(""));
        }
    }
    (out.join("\n") + "\n", left)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn module(body: &str) -> String {
        format!(
            "module m(a);\n    input wire  [15:0] a;\n    reg  [15:0] b;\n    reg  [31:0] c;\n    reg  [4:0] n$q;\n    reg  [4:0] n$d;\n    reg  f;\n    localparam  ninety = 16'h5a;\n\n    // Update code\n    always @(*) begin\n{body}\n    end\n\nendmodule\n"
        )
    }

    #[test]
    fn literals_take_the_width_of_their_operand_or_target() {
        let (m, _) = normalize_module(&module(
            "        n$d = n$q + 32'h1;\n        n$d = 32'h0;\n        if ((n$q == 32'h0) & f) begin\n        end",
        ));
        assert!(m.contains("        n$d = n$q + 5'h1;"), "{m}");
        assert!(m.contains("        n$d = 5'h0;"), "{m}");
        assert!(m.contains("        if ((n$q == 5'h0) & f) begin"), "{m}");
    }

    #[test]
    fn casts_become_extension_identity_or_truncation() {
        let (m, _) = normalize_module(&module(
            "        c = ((ninety - b) & 32'hffffffff);\n        b = ((c) & 16'hffff);\n        b = ((a) & 16'hffff);\n        b = ((c >> 32'h8) & 16'hffff);",
        ));
        // Zero-extended at its own width: a 16-bit difference, as rust-hdl computes it.
        assert!(m.contains("        c = {16'h0, ninety - b};"), "{m}");
        assert!(m.contains("        b = perch_trunc_32_16(c);"), "{m}");
        assert!(m.contains("        b = a;"), "{m}");
        assert!(
            m.contains("        b = perch_trunc_32_16(c >> 6'h8);")
                || m.contains("        b = perch_trunc_32_16(c >> 32'h8);"),
            "{m}"
        );
        assert!(m.contains("function [15:0] perch_trunc_32_16;"), "{m}");
    }

    #[test]
    fn unused_localparams_go() {
        let src = "module m(a);\n    localparam S$Idle = 0;\n    localparam S$Busy = 1;\n    localparam  k = 4'h3;\n    always @(*) x = S$Busy + k;\nendmodule\n";
        let out = drop_unused_localparams(src);
        assert!(
            !out.contains("S$Idle") && out.contains("S$Busy = 1") && out.contains("k = 4'h3"),
            "{out}"
        );
    }

    #[test]
    fn structure_is_kept_and_a_statement_it_cannot_parse_is_counted() {
        let src = module("        case (n$q)\n        5'h1: begin\n        end\n        endcase");
        assert_eq!(normalize_module(&src), (src.clone(), vec![]));
        let src = module("        n$d = n$q @ 5'h1;\n        $display(\"x\");");
        let (out, left) = normalize_module(&src);
        assert_eq!(out, src);
        assert_eq!(left, ["n$d = n$q @ 5'h1;", "$display(\"x\");"]);
    }
}
