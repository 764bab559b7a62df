//! Stepping along shortest paths, one search cell at a time (an adapter over vsearch's distance fields,
//! which give path lengths but not paths).

use vsearch::{DistanceField, SearchGrid, Traversability};

/// The 8-neighbours of `cell` the robot can step to, with the step length: no step into an untraversable cell
/// and no diagonal past an untraversable corner (the moves vsearch's distance fields count on unit grids).
pub fn neighbours(grid: &SearchGrid, trav: &Traversability, cell: usize) -> Vec<(usize, f64)> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let (x, y) = grid.coords(cell);
    let (x, y) = (x as i64, y as i64);
    let free = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && x < w
            && y < h
            && trav.is_traversable(grid.index(x as usize, y as usize))
    };
    let mut out = Vec::with_capacity(8);
    for dy in -1..=1 {
        for dx in -1..=1 {
            if (dx == 0 && dy == 0) || !free(x + dx, y + dy) {
                continue;
            }
            let step = if dx != 0 && dy != 0 {
                if !free(x + dx, y) || !free(x, y + dy) {
                    continue;
                }
                std::f64::consts::SQRT_2
            } else {
                1.0
            };
            out.push((grid.index((x + dx) as usize, (y + dy) as usize), step));
        }
    }
    out
}

/// The first cell after the field's source on a shortest path to `goal` (the source itself when `goal` is
/// the source), traced back from `goal` over `field`; `None` when `goal` cannot be reached.
pub fn first_step(
    grid: &SearchGrid,
    trav: &Traversability,
    field: &DistanceField,
    goal: usize,
) -> Option<usize> {
    let source = field.source();
    if goal == source {
        return Some(source);
    }
    if !field.get(goal).is_finite() {
        return None;
    }
    let mut cur = goal;
    for _ in 0..grid.len() {
        let pred = neighbours(grid, trav, cur)
            .into_iter()
            .map(|(n, step)| (n, field.get(n) + step))
            .min_by(|a, b| a.1.total_cmp(&b.1))?
            .0;
        if pred == source {
            return Some(cur);
        }
        cur = pred;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_around_a_wall_and_never_cut_corners() {
        // 5x5, a wall at x = 2 for y = 0..=3: from (0, 0) to (4, 0) the path goes over the top.
        let mut blocked = vec![false; 25];
        for y in 0..4 {
            blocked[y * 5 + 2] = true;
        }
        let g = SearchGrid::from_blocked(5, 5, blocked).unwrap();
        let t = Traversability::from_search_grid(&g);
        let mut cell = g.index(0, 0);
        let goal = g.index(4, 0);
        let mut length = 0.0;
        while cell != goal {
            let field = DistanceField::new(&t, cell).unwrap();
            let next = first_step(&g, &t, &field, goal).unwrap();
            let step = neighbours(&g, &t, cell)
                .into_iter()
                .find(|&(n, _)| n == next)
                .expect("a neighbour")
                .1;
            length += step;
            assert!(!g.is_blocked(next));
            cell = next;
        }
        let expect = DistanceField::new(&t, g.index(0, 0)).unwrap().get(goal);
        assert!((length - expect).abs() < 1e-9, "{length} vs {expect}");
        let field = DistanceField::new(&t, goal).unwrap();
        assert_eq!(first_step(&g, &t, &field, goal), Some(goal));
    }
}
