//! TSPLIB / CVRPLIB `.vrp` instances: `EUC_2D` coordinates or `EXPLICIT` weights (`FULL_MATRIX`,
//! `LOWER_ROW`, `UPPER_ROW`, `LOWER_DIAG_ROW`, `UPPER_DIAG_ROW`), with `NODE_COORD_SECTION`,
//! `DEMAND_SECTION`, `DEPOT_SECTION` and optional `DISPLAY_DATA_SECTION`. Header lines may use
//! `:` with any spacing or tabs. Every error names the line.
//!
//! The depot becomes node 0 and the other nodes follow in file order, so for CVRPLIB files (depot
//! first) node index `i` is CVRPLIB's customer number `i` in `.sol` files.

use crate::error::{Error, Result};
use crate::model::{Id, Point};

/// How an instance gives its distances.
#[derive(Clone, Debug, PartialEq)]
pub enum Weights {
    /// `EUC_2D`: from the coordinates.
    Euclidean,
    /// `EXPLICIT`: a full row-major matrix over the nodes in the instance's order (depot first).
    Matrix(Vec<f64>),
}

/// A parsed `.vrp` file, the depot first.
#[derive(Clone, Debug, PartialEq)]
pub struct VrpFile {
    pub name: String,
    pub ids: Vec<Id>,
    /// Coordinates (from `NODE_COORD_SECTION`, else `DISPLAY_DATA_SECTION`), if any.
    pub pos: Option<Vec<Point>>,
    pub demand: Vec<f64>,
    pub capacity: Option<f64>,
    pub weights: Weights,
    /// `VEHICLES`, when the file gives it.
    pub vehicles: Option<usize>,
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    Header,
    Coords,
    Display,
    Demand,
    Depot,
    Weights,
    Ignored,
}

struct Lines<'a> {
    file: &'a str,
}

impl Lines<'_> {
    fn num(&self, line: usize, tok: &str, what: &str) -> Result<f64> {
        match tok.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(Error::at(
                self.file,
                line,
                format!("{what} `{tok}` is not finite"),
            )),
            Err(_) => Err(Error::at(
                self.file,
                line,
                format!("{what} `{tok}` is not a number"),
            )),
        }
    }

    fn id(&self, line: usize, tok: &str) -> Result<u64> {
        tok.parse::<u64>().map_err(|_| {
            Error::at(
                self.file,
                line,
                format!("node id `{tok}` is not a whole number"),
            )
        })
    }
}

/// Parses the text of a `.vrp` file; `file` names it in error messages.
pub fn parse(text: &str, file: &str) -> Result<VrpFile> {
    let p = Lines { file };
    let mut name = String::new();
    let mut dimension: Option<usize> = None;
    let mut capacity = None;
    let mut vehicles = None;
    let mut weight_type: Option<String> = None;
    let mut weight_format: Option<String> = None;
    let mut coords: Vec<(usize, u64, Point)> = Vec::new();
    let mut display: Vec<(usize, u64, Point)> = Vec::new();
    let mut demands: Vec<(usize, u64, f64)> = Vec::new();
    let mut depots: Vec<(usize, u64)> = Vec::new();
    let mut depot_section_seen = false;
    let mut depot_closed = false;
    let mut weights: Vec<f64> = Vec::new();
    let mut weights_line = 0;
    let mut section = Section::Header;
    let mut last_line = 0;
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        last_line = line;
        let t = raw.trim();
        if t.is_empty() {
            continue;
        }
        if t == "EOF" {
            break;
        }
        let first = t.split_whitespace().next().unwrap_or("");
        let key = first.trim_end_matches(':').to_ascii_uppercase();
        let is_section = key.ends_with("_SECTION");
        if is_section {
            section = match key.as_str() {
                "NODE_COORD_SECTION" => Section::Coords,
                "DISPLAY_DATA_SECTION" => Section::Display,
                "DEMAND_SECTION" => Section::Demand,
                "DEPOT_SECTION" => {
                    depot_section_seen = true;
                    Section::Depot
                }
                "EDGE_WEIGHT_SECTION" => {
                    weights_line = line;
                    Section::Weights
                }
                _ => Section::Ignored,
            };
            continue;
        }
        if let Some((k, v)) = header(t)
            && (section == Section::Header || !k.chars().next().is_some_and(|c| c.is_ascii_digit()))
        {
            let v = v.trim().trim_matches('"').to_string();
            match k.as_str() {
                "NAME" => name = v,
                "DIMENSION" => {
                    dimension = Some(v.parse().map_err(|_| {
                        Error::at(file, line, format!("DIMENSION `{v}` is not a whole number"))
                    })?)
                }
                "CAPACITY" => capacity = Some(p.num(line, &v, "CAPACITY")?),
                "VEHICLES" => vehicles = v.parse().ok(),
                "EDGE_WEIGHT_TYPE" => weight_type = Some(v.to_ascii_uppercase()),
                "EDGE_WEIGHT_FORMAT" => weight_format = Some(v.to_ascii_uppercase()),
                "TYPE" => {
                    let ty = v.to_ascii_uppercase();
                    if ty != "CVRP" && ty != "TSP" && ty != "VRP" {
                        return Err(Error::at(file, line, format!("TYPE `{v}` is not CVRP")));
                    }
                }
                _ => {}
            }
            section = Section::Header;
            continue;
        }
        let toks: Vec<&str> = t.split_whitespace().collect();
        match section {
            Section::Header => {
                return Err(Error::at(
                    file,
                    line,
                    format!("unexpected line `{}`", short(t)),
                ));
            }
            Section::Coords | Section::Display => {
                if toks.len() < 3 {
                    return Err(Error::at(file, line, "a coordinate line needs `id x y`"));
                }
                let id = p.id(line, toks[0])?;
                let pt = Point::new(p.num(line, toks[1], "x")?, p.num(line, toks[2], "y")?);
                if section == Section::Coords {
                    &mut coords
                } else {
                    &mut display
                }
                .push((line, id, pt));
            }
            Section::Demand => {
                if toks.len() != 2 {
                    return Err(Error::at(file, line, "a demand line needs `id demand`"));
                }
                let id = p.id(line, toks[0])?;
                let d = p.num(line, toks[1], "demand")?;
                if d < 0.0 {
                    return Err(Error::at(file, line, format!("demand {d} is negative")));
                }
                demands.push((line, id, d));
            }
            Section::Depot => {
                for tok in toks {
                    if tok == "-1" {
                        depot_closed = true;
                    } else if !depot_closed {
                        depots.push((line, p.id(line, tok)?));
                    }
                }
            }
            Section::Weights => {
                for tok in toks {
                    let w = p.num(line, tok, "edge weight")?;
                    // A negative length would pay a robot for driving, and a route could then
                    // gain by any detour: no plan would be the shortest.
                    if w < 0.0 {
                        return Err(Error::at(
                            file,
                            line,
                            format!("edge weight {w} is negative"),
                        ));
                    }
                    weights.push(w);
                }
            }
            Section::Ignored => {}
        }
    }
    // EOF is optional in TSPLIB practice; truncation shows as missing data below.
    let end = last_line.max(1);
    let dim = dimension.ok_or_else(|| Error::at(file, end, "no DIMENSION in the header"))?;
    if dim == 0 {
        return Err(Error::at(
            file,
            end,
            "DIMENSION is 0: the instance has no depot",
        ));
    }
    let wt =
        weight_type.ok_or_else(|| Error::at(file, end, "no EDGE_WEIGHT_TYPE in the header"))?;
    if wt != "EUC_2D" && wt != "EXPLICIT" {
        return Err(Error::at(
            file,
            end,
            format!("EDGE_WEIGHT_TYPE `{wt}` is not supported (EUC_2D, EXPLICIT)"),
        ));
    }
    if demands.is_empty() {
        return Err(Error::at(
            file,
            end,
            "no DEMAND_SECTION (the file may be truncated)",
        ));
    }
    if demands.len() != dim {
        return Err(Error::at(
            file,
            demands.last().map_or(end, |d| d.0),
            format!(
                "DEMAND_SECTION has {} lines, DIMENSION says {dim}",
                demands.len()
            ),
        ));
    }
    // Node ids in DEMAND_SECTION order define the nodes.
    let file_ids: Vec<u64> = demands.iter().map(|d| d.1).collect();
    let mut seen = std::collections::HashMap::new();
    for &(line, id, _) in &demands {
        if let Some(prev) = seen.insert(id, line) {
            return Err(Error::at(
                file,
                line,
                format!("node {id} appears twice (first on line {prev})"),
            ));
        }
    }
    if !depot_section_seen {
        return Err(Error::at(file, end, "no DEPOT_SECTION"));
    }
    let (dline, depot) = match depots.as_slice() {
        [] => return Err(Error::at(file, end, "DEPOT_SECTION names no depot")),
        [d] => *d,
        [_, (l, _), ..] => return Err(Error::at(file, *l, "more than one depot is not supported")),
    };
    let depot_at = file_ids
        .iter()
        .position(|&i| i == depot)
        .ok_or_else(|| Error::at(file, dline, format!("depot {depot} is not a node")))?;
    let mut order: Vec<usize> = vec![depot_at];
    order.extend((0..dim).filter(|&i| i != depot_at));
    let index: std::collections::HashMap<u64, usize> = file_ids
        .iter()
        .enumerate()
        .map(|(k, &id)| (id, k))
        .collect();
    let place = |rows: &[(usize, u64, Point)], what: &str| -> Result<Option<Vec<Point>>> {
        if rows.is_empty() {
            return Ok(None);
        }
        if rows.len() != dim {
            return Err(Error::at(
                file,
                rows.last().map_or(end, |r| r.0),
                format!("{what} has {} lines, DIMENSION says {dim}", rows.len()),
            ));
        }
        let mut out = vec![None; dim];
        for &(line, id, pt) in rows {
            let k = *index.get(&id).ok_or_else(|| {
                Error::at(
                    file,
                    line,
                    format!("node {id} has coordinates but no demand"),
                )
            })?;
            if out[k].replace(pt).is_some() {
                return Err(Error::at(file, line, format!("node {id} appears twice")));
            }
        }
        Ok(Some(
            order
                .iter()
                .map(|&k| out[k].unwrap_or(Point::new(0.0, 0.0)))
                .collect(),
        ))
    };
    let pos = match place(&coords, "NODE_COORD_SECTION")? {
        Some(p) => Some(p),
        None => place(&display, "DISPLAY_DATA_SECTION")?,
    };
    let weights = if wt == "EUC_2D" {
        if coords.is_empty() {
            return Err(Error::at(file, end, "EUC_2D but no NODE_COORD_SECTION"));
        }
        Weights::Euclidean
    } else {
        let fmt = weight_format.unwrap_or_else(|| "FULL_MATRIX".into());
        let full =
            expand(&weights, dim, &fmt).map_err(|m| Error::at(file, weights_line.max(1), m))?;
        let mut m = vec![0.0; dim * dim];
        for (a, &i) in order.iter().enumerate() {
            for (b, &j) in order.iter().enumerate() {
                m[a * dim + b] = full[i * dim + j];
            }
        }
        Weights::Matrix(m)
    };
    Ok(VrpFile {
        name: if name.is_empty() {
            file.rsplit('/').next().unwrap_or(file).to_string()
        } else {
            name
        },
        ids: order.iter().map(|&k| Id::Num(file_ids[k])).collect(),
        pos,
        demand: order.iter().map(|&k| demands[k].2).collect(),
        capacity,
        weights,
        vehicles,
    })
}

/// `KEY : VALUE` or `KEY: VALUE` or `KEY VALUE`-less lines; the key upper-cased.
fn header(t: &str) -> Option<(String, String)> {
    let (k, v) = t.split_once(':')?;
    let k = k.trim();
    if k.is_empty() || k.contains(char::is_whitespace) {
        return None;
    }
    Some((k.to_ascii_uppercase(), v.to_string()))
}

fn short(t: &str) -> String {
    t.chars().take(40).collect()
}

/// The full `dim x dim` matrix from an `EDGE_WEIGHT_SECTION` in format `fmt`.
fn expand(w: &[f64], n: usize, fmt: &str) -> std::result::Result<Vec<f64>, String> {
    let tri = n * (n - 1) / 2;
    let want = match fmt {
        "FULL_MATRIX" => n * n,
        "LOWER_ROW" | "UPPER_ROW" => tri,
        "LOWER_DIAG_ROW" | "UPPER_DIAG_ROW" => tri + n,
        _ => return Err(format!("EDGE_WEIGHT_FORMAT `{fmt}` is not supported")),
    };
    if w.len() != want {
        return Err(format!(
            "EDGE_WEIGHT_SECTION has {} weights, {fmt} of DIMENSION {n} needs {want}",
            w.len()
        ));
    }
    let mut m = vec![0.0; n * n];
    let mut it = w.iter().copied();
    let mut set = |i: usize, j: usize, v: f64| {
        m[i * n + j] = v;
        m[j * n + i] = v;
    };
    match fmt {
        "FULL_MATRIX" => return Ok(w.to_vec()),
        "LOWER_ROW" => {
            (1..n).for_each(|i| (0..i).for_each(|j| set(i, j, it.next().unwrap_or(0.0))))
        }
        "UPPER_ROW" => {
            (0..n).for_each(|i| (i + 1..n).for_each(|j| set(i, j, it.next().unwrap_or(0.0))))
        }
        "LOWER_DIAG_ROW" => {
            (0..n).for_each(|i| (0..=i).for_each(|j| set(i, j, it.next().unwrap_or(0.0))))
        }
        _ => (0..n).for_each(|i| (i..n).for_each(|j| set(i, j, it.next().unwrap_or(0.0)))),
    }
    Ok(m)
}

#[cfg(test)]
mod tests;
