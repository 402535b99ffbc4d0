//! CVRPLIB `.sol` plans: one `Route #k: a b c` line per route, with CVRPLIB's numbering (the
//! depot is node 0 and the sites are numbered as the instance's nodes, which for a `.vrp` is the
//! file order), then `Cost N`, an integer when the total distance is one.
//!
//! `read` takes such a file back for the checker: blank lines and trailing spaces are accepted,
//! anything else that is not a route or the cost line is an error naming the line.

use crate::check::{Numbering, PlanClaims, SubmittedPlan, SubmittedRoute};
use crate::error::{Error, Result};
use crate::model::{Id, Instance};
use crate::plan::Report;
use std::fmt::Write;

/// A cost as CVRPLIB writes it: an integer when it is one, the full float otherwise.
pub fn format_cost(cost: f64) -> String {
    if cost.fract() == 0.0 && cost.abs() < 1e15 {
        format!("{cost:.0}")
    } else {
        format!("{cost}")
    }
}

/// The `.sol` text of `report` on `inst` (empty routes are left out).
pub fn write(_inst: &Instance, report: &Report) -> String {
    let mut out = String::new();
    for (k, r) in report
        .routes
        .iter()
        .filter(|r| !r.sites.is_empty())
        .enumerate()
    {
        let _ = write!(out, "Route #{}:", k + 1);
        for s in &r.sites {
            let _ = write!(out, " {s}");
        }
        out.push('\n');
    }
    let _ = writeln!(out, "Cost {}", format_cost(report.total_distance));
    out
}

/// Reads a `.sol` plan for the checker; errors name the line.
pub fn read(text: &str, file: &str) -> Result<SubmittedPlan> {
    let mut plan = SubmittedPlan::new(file, Numbering::Indices);
    let mut cost = None;
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let t = raw.trim();
        if t.is_empty() {
            continue;
        }
        if cost.is_some() {
            return Err(Error::at(
                file,
                line,
                format!("text after the Cost line: `{}`", short(t)),
            ));
        }
        if let Some(rest) = t.strip_prefix("Route") {
            let rest = rest.trim_start();
            let Some(rest) = rest.strip_prefix('#') else {
                return Err(Error::at(
                    file,
                    line,
                    "a route line reads `Route #k: sites...`",
                ));
            };
            let Some((num, sites)) = rest.split_once(':') else {
                return Err(Error::at(
                    file,
                    line,
                    "the route number is not followed by `:`",
                ));
            };
            let num = num.trim();
            if num.parse::<u64>().is_err() {
                return Err(Error::at(
                    file,
                    line,
                    format!("route number `{}` is not a whole number", short(num)),
                ));
            }
            let sites = sites
                .split_whitespace()
                .map(|tok| {
                    tok.parse::<u64>().map(Id::Num).map_err(|_| {
                        Error::at(
                            file,
                            line,
                            format!("site `{}` is not a whole number", short(tok)),
                        )
                    })
                })
                .collect::<Result<Vec<Id>>>()?;
            plan.routes.push(SubmittedRoute {
                robot: None,
                sites,
                label: format!("line {line} (Route #{num})"),
                claims: Default::default(),
            });
        } else if let Some(rest) = t.strip_prefix("Cost") {
            let tok = rest.trim();
            let value = tok
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    Error::at(file, line, format!("cost `{}` is not a number", short(tok)))
                })?;
            let decimals = tok.split_once('.').map_or(0, |(_, f)| {
                f.chars().take_while(char::is_ascii_digit).count()
            });
            cost = Some((value, decimals));
        } else {
            return Err(Error::at(
                file,
                line,
                format!("expected `Route #k: ...` or `Cost N`, found `{}`", short(t)),
            ));
        }
    }
    if cost.is_none() && plan.routes.is_empty() {
        return Err(Error::input(
            file,
            "no `Route #k:` line and no `Cost` line: not a .sol plan",
        ));
    }
    plan.claims = PlanClaims {
        cost,
        ..Default::default()
    };
    Ok(plan)
}

fn short(t: &str) -> String {
    t.chars().take(40).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formats::{Overrides, load_text};
    use crate::plan::{Plan, Report};

    const VRP: &str = "NAME : t\nTYPE : CVRP\nDIMENSION : 4\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 10\n\
        NODE_COORD_SECTION\n1 0 0\n2 3 4\n3 -3 4\n4 0 -2\nDEMAND_SECTION\n1 0\n2 1\n3 1\n4 1\nDEPOT_SECTION\n1\n-1\nEOF\n";

    #[test]
    fn writes_cvrplib_numbering_and_an_integer_cost() {
        let inst = load_text(VRP, "t.vrp", None, &Overrides::default()).unwrap();
        let report = Report::new(&inst, &Plan::from_routes(vec![vec![1, 2], vec![3]]));
        assert_eq!(
            write(&inst, &report),
            "Route #1: 1 2\nRoute #2: 3\nCost 20\n"
        );
        let back = read(&write(&inst, &report), "t.sol").unwrap();
        assert_eq!(back.routes[0].sites, vec![Id::Num(1), Id::Num(2)]);
        assert_eq!(back.claims.cost, Some((20.0, 0)));
    }

    #[test]
    fn fractional_costs_keep_full_precision() {
        assert_eq!(format_cost(375.0), "375");
        assert_eq!(format_cost(375.2799), "375.2799");
        assert_eq!(format_cost(0.1 + 0.2), "0.30000000000000004");
    }

    #[test]
    fn tolerates_blank_lines_and_trailing_spaces() {
        let p = read(
            "Route #1: 1 \n\n  Route #2: 8 5 3  \r\nCost 247.50  \n\n",
            "x.sol",
        )
        .unwrap();
        assert_eq!(p.routes.len(), 2);
        assert_eq!(p.routes[1].sites, vec![Id::Num(8), Id::Num(5), Id::Num(3)]);
        assert_eq!(p.claims.cost, Some((247.5, 2)));
        assert!(
            read("Route #1:\nCost 0\n", "x.sol").unwrap().routes[0]
                .sites
                .is_empty()
        );
    }

    #[test]
    fn errors_name_the_line() {
        for (text, line) in [
            ("Route #1: 1 2\nRoute #2: 3 x\n", 2),
            ("Route #1: 1 2\nRoute 2: 3\n", 2),
            ("Route #a: 1\n", 1),
            ("Route #1 1 2\n", 1),
            ("Route #1: 1\nCost 12\nRoute #2: 2\n", 3),
            ("Route #1: 1\nCost abc\n", 2),
            ("Route #1: 1\nhello\n", 2),
        ] {
            let err = read(text, "x.sol").unwrap_err().to_string();
            assert!(
                err.starts_with(&format!("x.sol:{line}:")),
                "{text:?}: {err}"
            );
        }
        assert!(read("\n\n", "x.sol").is_err());
    }
}
