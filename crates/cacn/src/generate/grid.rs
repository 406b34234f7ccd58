//! A matrix of crossing routes.

use super::{scenario, spec};
use crate::math::{Real, Vec3};
use crate::scenario::Scenario;

/// Options of [`grid`].
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// East-bound routes (rows), one UAV each. Default 4.
    pub rows: usize,
    /// North-bound routes (columns), one UAV each. Default 4.
    pub cols: usize,
    /// Distance between neighbouring parallel routes (m). Default 300 m.
    pub spacing_m: Real,
    /// Distance flown before the first crossing and after the last (m). Default 500 m.
    pub lead_m: Real,
    /// Altitude of all (m). Default 100 m.
    pub altitude_m: Real,
}

impl Default for Grid {
    fn default() -> Self {
        Self {
            rows: 4,
            cols: 4,
            spacing_m: 300.0,
            lead_m: 500.0,
            altitude_m: 100.0,
        }
    }
}

/// A matrix of crossing routes: `rows` east-bound routes at y = 0, s, 2s… and `cols`
/// north-bound routes at x = 0, s, 2s… (s = `spacing_m`), one UAV on each, all starting
/// `lead_m` before the grid and ending `lead_m` past it, at one altitude. Row UAV i and
/// column UAV j reach their crossing (j·s, i·s) at the same time exactly when i = j, so the
/// diagonal crossings are conflicts and the others near misses at a distance of
/// |i − j|·s·√2/2 (m) at closest approach.
///
/// UAVs are named `R{i}` and `C{j}` (from 1).
///
/// # Examples
/// ```
/// use cacn::generate::{Grid, grid};
/// let s = grid(&Grid::default());
/// assert_eq!(s.uavs.len(), 8);
/// assert!(s.validate().is_empty());
/// ```
///
/// # Complexity
/// O(rows + cols).
pub fn grid(o: &Grid) -> Scenario {
    let s = o.spacing_m;
    let width = o.cols.saturating_sub(1) as Real * s;
    let height = o.rows.saturating_sub(1) as Real * s;
    let z = o.altitude_m;
    let mut uavs = Vec::with_capacity(o.rows + o.cols);
    for i in 0..o.rows {
        let y = i as Real * s;
        uavs.push(spec(
            format!("R{}", i + 1),
            Vec3::new(-o.lead_m, y, z),
            Vec3::new(width + o.lead_m, y, z),
        ));
    }
    for j in 0..o.cols {
        let x = j as Real * s;
        uavs.push(spec(
            format!("C{}", j + 1),
            Vec3::new(x, -o.lead_m, z),
            Vec3::new(x, height + o.lead_m, z),
        ));
    }
    scenario(format!("grid-{}x{}-s{}", o.rows, o.cols, s), uavs)
}
