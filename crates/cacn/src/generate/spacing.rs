//! Points kept at least a gap apart, for the random families' starts and goals.

use crate::math::{Real, Vec3};

/// Points drawn so far, filed in a grid of cells `gap` wide, so that "is any within `gap` of
/// this one" looks at the nine cells around it instead of every point: the random families
/// draw thousands of starts (`cacn bench` a hundred thousand). The answer is that of testing
/// every point: one within `gap` lies in a neighbouring cell.
pub(super) struct SpacedPoints {
    gap: Real,
    cells: rustc_hash::FxHashMap<(i64, i64), Vec<Vec3>>,
}

impl SpacedPoints {
    pub(super) fn new(gap: Real) -> Self {
        Self {
            gap,
            cells: Default::default(),
        }
    }

    fn cell(&self, p: Vec3) -> (i64, i64) {
        let cell = self.gap.max(1e-9);
        ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64)
    }

    /// Whether no point so far lies closer than `gap` to `p` (in 3D; pass z = 0 throughout
    /// for horizontal distances).
    pub(super) fn is_clear(&self, p: Vec3) -> bool {
        let (cx, cy) = self.cell(p);
        (-1..=1).all(|dx| {
            (-1..=1).all(|dy| {
                self.cells
                    .get(&(cx + dx, cy + dy))
                    .is_none_or(|v| v.iter().all(|&q| (q - p).length() >= self.gap))
            })
        })
    }

    pub(super) fn insert(&mut self, p: Vec3) {
        let c = self.cell(p);
        self.cells.entry(c).or_default().push(p);
    }
}
