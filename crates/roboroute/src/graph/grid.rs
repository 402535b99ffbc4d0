//! Grid maps (MovingAI benchmark maps, `type octile`) as networks: every free cell is a node,
//! joined to its 4 orthogonal neighbours at cost 1 and, with 8-connectivity, to its diagonal
//! neighbours at cost sqrt 2 without cutting a corner (a diagonal step needs both orthogonal cells
//! beside it free), as in the MovingAI octile convention.
//!
//! Coordinates are the file's: `x` is the column from 0 at the left, `y` the row from 0 at the
//! top (so `y` grows downwards, as in the file). Node positions are `(x, y)` of the cell and the
//! node of cell `(x, y)` has the id `Id::Name("x,y")` (no space), which is what a plan's path
//! lists.
//!
//! ```
//! use roboroute::graph::{Cell, Connectivity, Grid};
//! let mut grid = Grid::new(3, 2, vec![Cell::Free; 6]);
//! grid.set(1, 0, Cell::Obstacle);
//! let g = grid.network(Connectivity::Eight);
//! assert_eq!(g.network.len(), 5);
//! let v = g.node(2, 1).unwrap();
//! assert_eq!(g.network.id(v).to_string(), "2,1");
//! assert_eq!(g.node(1, 0), None); // an obstacle has no node
//! ```

use super::{Arc, ArcStatus, Network};
use crate::model::{Id, Point};

/// What a grid cell is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cell {
    /// Passable (`.`, `G`, `S` in a MovingAI map).
    Free,
    /// Not passable (`@`, `O`, `T`, `W`).
    Obstacle,
    /// Passable in the map file but closed by the mission (`map.blocked`).
    Blocked,
}

/// Which neighbours a cell is joined to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Connectivity {
    /// Up, down, left, right (cost 1).
    Four,
    /// Also the diagonals (cost sqrt 2), without corner cutting.
    Eight,
}

/// A rectangular grid of cells, row by row from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    width: usize,
    height: usize,
    cells: Vec<Cell>,
}

/// A grid's network, with the node of each cell.
#[derive(Clone, Debug)]
pub struct GridNetwork {
    pub network: Network,
    width: usize,
    /// `node_at[y * width + x]`: the node of cell `(x, y)`, `u32::MAX` where not free.
    node_at: Vec<u32>,
}

impl GridNetwork {
    /// The node of cell `(x, y)`; `None` outside the grid or on a cell that is not free.
    pub fn node(&self, x: i64, y: i64) -> Option<u32> {
        let height = self.node_at.len() / self.width.max(1);
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= height {
            return None;
        }
        let v = self.node_at[y as usize * self.width + x as usize];
        (v != u32::MAX).then_some(v)
    }
}

/// The id of the node of cell `(x, y)`.
pub fn cell_id(x: usize, y: usize) -> Id {
    Id::Name(format!("{x},{y}"))
}

impl Grid {
    /// A `width x height` grid; `cells` row by row from the top (`cells.len() == width * height`).
    pub fn new(width: usize, height: usize, cells: Vec<Cell>) -> Grid {
        assert_eq!(cells.len(), width * height, "cells must fill the grid");
        Grid {
            width,
            height,
            cells,
        }
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    /// The cell at `(x, y)`; `None` outside the grid.
    pub fn get(&self, x: i64, y: i64) -> Option<Cell> {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return None;
        }
        Some(self.cells[y as usize * self.width + x as usize])
    }

    /// Sets cell `(x, y)` (which must be inside the grid).
    pub fn set(&mut self, x: usize, y: usize, cell: Cell) {
        self.cells[y * self.width + x] = cell;
    }

    /// The horizontal runs of `kind` cells, row by row from the top: `[x, y, length]` for cells
    /// `(x, y) .. (x + length - 1, y)`. A warehouse map's shelves are a few hundred runs where
    /// they are thousands of cells, so drawings use runs.
    ///
    /// ```
    /// use roboroute::graph::{Cell, Grid};
    /// use Cell::{Free as F, Obstacle as O};
    /// let g = Grid::new(4, 2, vec![O, O, F, O, F, O, O, O]);
    /// assert_eq!(g.runs(O), vec![[0, 0, 2], [3, 0, 1], [1, 1, 3]]);
    /// ```
    pub fn runs(&self, kind: Cell) -> Vec<[usize; 3]> {
        let mut out = Vec::new();
        for (y, row) in self.cells.chunks(self.width.max(1)).enumerate() {
            let mut x = 0;
            while x < row.len() {
                if row[x] != kind {
                    x += 1;
                    continue;
                }
                let start = x;
                while x < row.len() && row[x] == kind {
                    x += 1;
                }
                out.push([start, y, x - start]);
            }
        }
        out
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c == Cell::Free).count()
    }

    fn free(&self, x: i64, y: i64) -> bool {
        self.get(x, y) == Some(Cell::Free)
    }

    /// The network of the free cells: nodes numbered row by row from the top, two-way arcs of
    /// length 1 (orthogonal) and sqrt 2 (diagonal, 8-connectivity only, never past an obstacle's
    /// corner).
    pub fn network(&self, connectivity: Connectivity) -> GridNetwork {
        let (w, h) = (self.width, self.height);
        let mut node_at = vec![u32::MAX; w * h];
        let mut ids = Vec::new();
        let mut pos = Vec::new();
        for y in 0..h {
            for x in 0..w {
                if self.cells[y * w + x] == Cell::Free {
                    node_at[y * w + x] = ids.len() as u32;
                    ids.push(cell_id(x, y));
                    pos.push(Point::new(x as f64, y as f64));
                }
            }
        }
        let mut arcs = Vec::with_capacity(ids.len() * 4);
        let mut join = |a: u32, b: u32, length: f64| {
            arcs.push(Arc {
                from: a,
                to: b,
                length,
                status: ArcStatus::TwoWay,
            })
        };
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                if !self.free(x, y) {
                    continue;
                }
                let at = |x: i64, y: i64| node_at[y as usize * w + x as usize];
                let v = at(x, y);
                let (east, south) = (self.free(x + 1, y), self.free(x, y + 1));
                if east {
                    join(v, at(x + 1, y), 1.0);
                }
                if south {
                    join(v, at(x, y + 1), 1.0);
                }
                if connectivity == Connectivity::Eight {
                    if east && south && self.free(x + 1, y + 1) {
                        join(v, at(x + 1, y + 1), std::f64::consts::SQRT_2);
                    }
                    if south && self.free(x - 1, y) && self.free(x - 1, y + 1) {
                        join(v, at(x - 1, y + 1), std::f64::consts::SQRT_2);
                    }
                }
            }
        }
        GridNetwork {
            network: Network::new(ids, pos, &arcs),
            width: w,
            node_at,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::dijkstra;

    /// A grid from rows of `.` and `@`.
    fn grid(rows: &[&str]) -> Grid {
        let cells = rows
            .iter()
            .flat_map(|r| r.chars())
            .map(|c| if c == '@' { Cell::Obstacle } else { Cell::Free })
            .collect();
        Grid::new(rows[0].len(), rows.len(), cells)
    }

    fn dist(g: &GridNetwork, a: (i64, i64), b: (i64, i64)) -> f64 {
        let s = g.node(a.0, a.1).unwrap();
        dijkstra(&g.network, s, None).dist[g.node(b.0, b.1).unwrap() as usize]
    }

    #[test]
    fn octile_costs_on_an_open_grid() {
        let g = grid(&["....", "....", "...."]).network(Connectivity::Eight);
        assert_eq!(dist(&g, (0, 0), (1, 1)), std::f64::consts::SQRT_2);
        // 3 across, 2 down: 2 diagonals and 1 straight step.
        assert!((dist(&g, (0, 0), (3, 2)) - (1.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12);
        assert_eq!(g.network.arc_count(), 2 * (9 + 8 + 6 + 6));
    }

    #[test]
    fn no_corner_cutting_past_an_obstacle() {
        // (1,0) is an obstacle: (0,0) -> (1,1) may not go diagonally past its corner, and neither
        // may (2,0) -> (1,1) nor (0,1) -> ... (0,1)-(1,0) involves the obstacle itself.
        let g = grid(&[".@.", "...", "..."]).network(Connectivity::Eight);
        assert_eq!(dist(&g, (0, 0), (1, 1)), 2.0);
        assert_eq!(dist(&g, (2, 0), (1, 1)), 2.0);
        // Diagonals away from the obstacle remain.
        assert_eq!(dist(&g, (0, 1), (1, 2)), std::f64::consts::SQRT_2);
        let open = grid(&["...", "...", "..."]).network(Connectivity::Eight);
        assert_eq!(dist(&open, (0, 0), (1, 1)), std::f64::consts::SQRT_2);
    }

    #[test]
    fn four_connectivity_has_no_diagonals() {
        let g = grid(&["...", "...", "..."]).network(Connectivity::Four);
        assert_eq!(dist(&g, (0, 0), (2, 2)), 4.0);
        assert_eq!(g.network.arc_count(), 2 * 12);
    }

    #[test]
    fn nodes_name_their_cells_and_sit_on_them() {
        let g = grid(&["@..", "..@"]).network(Connectivity::Eight);
        let v = g.node(1, 1).unwrap();
        assert_eq!(g.network.id(v), &Id::Name("1,1".into()));
        assert_eq!(g.network.pos(v), Point::new(1.0, 1.0));
        assert_eq!(g.node(0, 0), None);
        assert_eq!(g.node(3, 0), None);
        assert_eq!(g.node(-1, 0), None);
        assert_eq!(g.network.len(), 4);
    }

    #[test]
    fn a_wall_splits_the_grid() {
        let g = grid(&[".@.", ".@.", ".@."]).network(Connectivity::Eight);
        assert_eq!(dist(&g, (0, 0), (2, 2)), f64::INFINITY);
    }
}
