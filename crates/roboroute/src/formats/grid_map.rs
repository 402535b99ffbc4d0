//! MovingAI grid maps (`type octile`, the format of the Moving AI Lab's pathfinding benchmarks,
//! Sturtevant 2012): a header of `type`, `height` and `width` lines (any order), a `map` line,
//! then `height` rows of `width` characters. Passable: `.`, `G`, `S`; obstacles: `@`, `O`, `T`,
//! `W`. Errors name the line (and column for a bad character).
//!
//! ```
//! use roboroute::formats::grid_map;
//! use roboroute::graph::Cell;
//! let g = grid_map::parse("type octile\nheight 2\nwidth 3\nmap\n..@\nT.G\n", "m.map").unwrap();
//! assert_eq!((g.width(), g.height()), (3, 2));
//! assert_eq!(g.get(2, 0), Some(Cell::Obstacle));
//! assert_eq!(g.get(2, 1), Some(Cell::Free));
//! let err = grid_map::parse("type octile\nheight 1\nwidth 2\nmap\n.x\n", "m.map").unwrap_err();
//! assert_eq!(err.to_string(), "m.map:5: column 2: `x` is not a map character (passable . G S, obstacles @ O T W)");
//! ```

use crate::error::{Error, Result};
use crate::graph::{Cell, Grid};

/// Largest width or height accepted (guards against absurd headers).
const MAX_SIDE: usize = 1 << 15;

fn cell(c: char) -> Option<Cell> {
    match c {
        '.' | 'G' | 'S' => Some(Cell::Free),
        '@' | 'O' | 'T' | 'W' => Some(Cell::Obstacle),
        _ => None,
    }
}

/// Parses a MovingAI map; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Grid> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
    let (mut height, mut width, mut kind) = (None, None, None);
    let mut last = 0;
    loop {
        let Some((no, line)) = lines.next() else {
            return Err(Error::at(
                file,
                last + 1,
                "the file ends before the `map` line",
            ));
        };
        last = no;
        let mut words = line.split_whitespace();
        let (key, value) = (words.next(), words.next());
        let number = |v: Option<&str>, what: &str| -> Result<usize> {
            let n = v.and_then(|v| v.parse::<usize>().ok()).ok_or_else(|| {
                Error::at(
                    file,
                    no,
                    format!(
                        "{what}: expected a whole number, found `{}`",
                        v.unwrap_or("")
                    ),
                )
            })?;
            if n == 0 || n > MAX_SIDE {
                return Err(Error::at(
                    file,
                    no,
                    format!("{what} {n} is out of range (1..={MAX_SIDE})"),
                ));
            }
            Ok(n)
        };
        match key {
            None => continue,
            Some("type") => kind = Some(value.unwrap_or("").to_string()),
            Some("height") => height = Some(number(value, "height")?),
            Some("width") => width = Some(number(value, "width")?),
            Some("map") => break,
            Some(other) => {
                return Err(Error::at(
                    file,
                    no,
                    format!("unknown header line `{other}` (expected type, height, width or map)"),
                ));
            }
        }
    }
    match kind.as_deref() {
        Some("octile") => {}
        Some(t) => {
            return Err(Error::at(
                file,
                1,
                format!("map type `{t}` is not supported (only `octile`)"),
            ));
        }
        None => return Err(Error::at(file, last, "no `type` line before `map`")),
    }
    let height = height.ok_or_else(|| Error::at(file, last, "no `height` line before `map`"))?;
    let width = width.ok_or_else(|| Error::at(file, last, "no `width` line before `map`"))?;
    let mut cells = Vec::with_capacity(width * height);
    for row in 0..height {
        let Some((no, line)) = lines.next() else {
            return Err(Error::at(
                file,
                last + 1,
                format!("the map has {row} rows; the header says height {height}"),
            ));
        };
        last = no;
        let mut n = 0;
        for (col, c) in line.chars().enumerate() {
            let k = cell(c).ok_or_else(|| {
                Error::at(file, no, format!("column {}: `{c}` is not a map character (passable . G S, obstacles @ O T W)", col + 1))
            })?;
            if col < width {
                cells.push(k);
            }
            n += 1;
        }
        if n != width {
            return Err(Error::at(
                file,
                no,
                format!("row {row} has {n} cells; the header says width {width}"),
            ));
        }
    }
    if let Some((no, _)) = lines.find(|(_, l)| !l.trim().is_empty()) {
        return Err(Error::at(
            file,
            no,
            format!("text after the {height} rows of the map"),
        ));
    }
    Ok(Grid::new(width, height, cells))
}

/// Reads the map at `path`.
pub fn load(path: &std::path::Path) -> Result<Grid> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        file: file.clone(),
        source,
    })?;
    parse(&text, &file)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse(text, "m.map").unwrap_err().to_string()
    }

    #[test]
    fn reads_every_cell_kind_and_crlf() {
        let g = parse(
            "type octile\r\nheight 1\r\nwidth 7\r\nmap\r\n.GS@OTW\r\n",
            "m",
        )
        .unwrap();
        let kinds: Vec<Cell> = (0..7).map(|x| g.get(x, 0).unwrap()).collect();
        assert_eq!(&kinds[..3], &[Cell::Free; 3]);
        assert_eq!(&kinds[3..], &[Cell::Obstacle; 4]);
        assert_eq!(g.free_count(), 3);
    }

    #[test]
    fn header_errors_name_the_line() {
        assert_eq!(
            err("type octile\nheight x\nwidth 2\nmap\n.."),
            "m.map:2: height: expected a whole number, found `x`"
        );
        assert_eq!(
            err("type octile\nheight 1\nmap\n.."),
            "m.map:3: no `width` line before `map`"
        );
        assert_eq!(
            err("type hex\nheight 1\nwidth 2\nmap\n.."),
            "m.map:1: map type `hex` is not supported (only `octile`)"
        );
        assert_eq!(
            err("type octile\nheight 1\nwidth 2\n"),
            "m.map:4: the file ends before the `map` line"
        );
        assert_eq!(
            err("type octile\nsize 3\n"),
            "m.map:2: unknown header line `size` (expected type, height, width or map)"
        );
        assert!(err("type octile\nheight 0\nwidth 2\nmap\n").contains("out of range"));
    }

    #[test]
    fn body_errors_name_the_line() {
        let head = "type octile\nheight 2\nwidth 3\nmap\n";
        assert_eq!(
            err(&format!("{head}...\n..\n")),
            "m.map:6: row 1 has 2 cells; the header says width 3"
        );
        assert_eq!(
            err(&format!("{head}....\n...\n")),
            "m.map:5: row 0 has 4 cells; the header says width 3"
        );
        assert_eq!(
            err(&format!("{head}...\n")),
            "m.map:6: the map has 1 rows; the header says height 2"
        );
        assert_eq!(
            err(&format!("{head}...\n...\n...\n")),
            "m.map:7: text after the 2 rows of the map"
        );
        assert!(err(&format!("{head}...\n.#.\n")).starts_with("m.map:6: column 2: `#`"));
        // Trailing blank lines are fine.
        assert!(parse(&format!("{head}...\n...\n\n\n"), "m").is_ok());
    }

    fn shared_map(name: &str) -> Option<std::path::PathBuf> {
        let mut dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf();
        loop {
            let p = dir.join("maps").join(name);
            if p.exists() {
                return Some(p);
            }
            if !dir.pop() {
                return None;
            }
        }
    }

    #[test]
    fn loads_the_warehouse_maps() {
        for (name, w, h) in [
            ("warehouse-20-40-10-2-1.map", 321, 123),
            ("warehouse-20-40-10-2-2.map", 340, 164),
        ] {
            let path = shared_map(name).expect("maps/ in the repository");
            let g = load(&path).unwrap();
            assert_eq!((g.width(), g.height()), (w, h), "{name}");
            assert!(g.free_count() > 20_000, "{name}: {}", g.free_count());
        }
        let missing = load(std::path::Path::new("no/such.map"))
            .unwrap_err()
            .to_string();
        assert!(missing.starts_with("no/such.map: cannot read"), "{missing}");
    }
}
