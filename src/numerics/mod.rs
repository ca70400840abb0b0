//! Small numerical helpers shared by several layers: nearest values on a grid, the
//! Euclidean distance, space-filling samples ([`sampling`]), the sampled receptance
//! ([`receptance`]). A leaf module: it imports nothing from the crate.

pub mod receptance;
pub mod sampling;

pub use receptance::Receptance;

/// Index of the value of `values` (any order) nearest `x`: the first of equally near ones.
pub fn nearest_index(values: &[f64], x: f64) -> usize {
    let mut best = 0;
    for (i, v) in values.iter().enumerate() {
        if (v - x).abs() < (values[best] - x).abs() {
            best = i;
        }
    }
    best
}

/// Index of the value of the increasing `grid` nearest `x` by bisection: the lower of two
/// equally near ones, the ends beyond the grid.
pub fn nearest_in_increasing(grid: &[f64], x: f64) -> usize {
    let i = grid.partition_point(|&g| g < x);
    if i == 0 {
        0
    } else if i >= grid.len() {
        grid.len() - 1
    } else if (grid[i] - x) < (x - grid[i - 1]) {
        i
    } else {
        i - 1
    }
}

/// Euclidean distance between two points of the same dimension.
pub fn euclidean_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_nearest_agree_on_an_increasing_grid() {
        let grid = [0.0, 1.0, 2.5, 4.0];
        for x in [-1.0, 0.4, 0.5, 0.6, 1.75, 3.9, 10.0] {
            assert_eq!(
                nearest_index(&grid, x),
                nearest_in_increasing(&grid, x),
                "x = {x}"
            );
        }
        assert_eq!(nearest_index(&[3.0, 1.0, 2.0], 1.2), 1);
        assert_eq!(euclidean_distance(&[0.0, 3.0], &[4.0, 0.0]), 5.0);
    }
}
