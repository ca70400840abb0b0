//! The front at the objectives' resolution: epsilon-box dominance (Laumanns, Thiele, Deb
//! and Zitzler 2002, "Combining convergence and diversity in evolutionary multiobjective
//! optimization", Evolutionary Computation 10(3)).
//!
//! Two designs whose levels differ by less than a meter can show are one design to the
//! engineer, but exact dominance gives each its own front place: a simulated front then
//! fills with designs that differ in the fourth decimal of a dB. Here objective space is cut
//! into boxes of the resolution's size; a box is kept when no other occupied box dominates
//! it, and each kept box keeps one design (one that no other design of the box dominates,
//! the nearest to the box's best corner, the first evaluated on a tie). Every design left
//! out is then within one resolution of a kept one in every objective (the paper's
//! epsilon-approximation property): `kept_i <= left_out_i + resolution_i` on the scale of
//! the resolution.
//!
//! **Box edges.** Boxes sit on a grid, so two designs 0.04 dB apart can fall either side of
//! a grid line and each keep a place the other does not dominate only by the grid: the case
//! study's patches at 14.1 V / 1783 Hz (peak 60.477 dB, total 56.5 dB) against 3.8 V /
//! 1757 Hz (60.507 dB, 55.9 dB, a tenth of the effort). So a kept design also goes when
//! another kept one is decisively better: no worse than it by more than one resolution in
//! any objective and better by more than one in some (by any amount where the objective is
//! exact), the better one being itself decisively beaten by none. Every design left out is
//! then within two resolutions of a kept one.

use serde::{Deserialize, Serialize};

use super::archive::{dominates, non_dominated};

/// The smallest difference of one objective that counts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Resolution {
    /// Every difference counts (plain Pareto dominance).
    Exact,
    /// Differences below this, in the objective's own unit (e.g. dB for a level), do not
    /// count.
    Absolute(f64),
    /// The objective is a positive power-like quantity compared on a level scale:
    /// differences of `10 log10(value)` below this many dB do not count.
    Decibel(f64),
}

impl Resolution {
    /// The objective on the box scale (boxes of width 1) and its box number; `Exact`
    /// keeps the value itself as its own box.
    fn scaled(self, value: f64) -> (f64, f64) {
        let Some(width) = self.width() else {
            return (value, value);
        };
        let s = match self {
            Self::Decibel(_) => 10.0 * value.log10(),
            _ => value,
        } / width;
        (s, s.floor())
    }

    /// The box width, on the objective's scale; `None` where every difference counts
    /// (`Exact`, and a NaN or non-positive width, which resolves nothing).
    fn width(self) -> Option<f64> {
        match self {
            Self::Exact => None,
            Self::Absolute(eps) | Self::Decibel(eps) => (eps > 0.0).then_some(eps),
        }
    }
}

/// Whether `reference` is as good as `point` in every objective: no worse anywhere, where
/// an [`Resolution::Absolute`] objective lets it be worse by less than the resolution (a
/// difference a meter cannot show); the other objectives count every difference.
pub fn as_good_within_resolution(
    reference: &[f64],
    point: &[f64],
    resolutions: &[Resolution],
) -> bool {
    point.iter().zip(reference).enumerate().all(|(k, (p, r))| {
        let slack = match resolutions.get(k) {
            Some(Resolution::Absolute(w)) => *w,
            _ => 0.0,
        };
        *r <= *p + slack
    })
}

/// Indices (ascending) of the front of `points` at `resolutions` (one per objective; an
/// empty slice, or all [`Resolution::Exact`], gives [`non_dominated`]'s front).
pub fn resolved_front(points: &[Vec<f64>], resolutions: &[Resolution]) -> Vec<usize> {
    if resolutions.iter().all(|r| r.width().is_none()) {
        return non_dominated(points);
    }
    let resolution = |i: usize| resolutions.get(i).copied().unwrap_or(Resolution::Exact);
    let scaled: Vec<Vec<(f64, f64)>> = points
        .iter()
        .map(|p| {
            p.iter()
                .enumerate()
                .map(|(i, v)| resolution(i).scaled(*v))
                .collect()
        })
        .collect();
    let boxes: Vec<Vec<f64>> = scaled
        .iter()
        .map(|p| p.iter().map(|(_, b)| *b).collect())
        .collect();
    // One index per occupied, non-dominated box (`non_dominated` keeps the first of equal
    // vectors), then the box's representative.
    let mut front: Vec<usize> = non_dominated(&boxes)
        .into_iter()
        .map(|k| {
            let members: Vec<usize> = (0..points.len())
                .filter(|j| boxes[*j] == boxes[k])
                .collect();
            let corner_distance = |j: usize| -> f64 {
                scaled[j]
                    .iter()
                    .map(|(s, b)| {
                        if (s - b).is_finite() {
                            (s - b).powi(2)
                        } else {
                            0.0
                        }
                    })
                    .sum()
            };
            members
                .iter()
                .copied()
                .filter(|j| !members.iter().any(|o| dominates(&points[*o], &points[*j])))
                .min_by(|a, b| {
                    corner_distance(*a)
                        .total_cmp(&corner_distance(*b))
                        .then(a.cmp(b))
                })
                .unwrap_or(k)
        })
        .collect();
    // Box edges (module doc): no worse beyond one resolution anywhere (by nothing where
    // exact), better beyond one somewhere.
    let slack = |i: usize| f64::from(u8::from(resolution(i).width().is_some()));
    let decisively = |a: usize, b: usize| {
        let pairs = || {
            scaled[a]
                .iter()
                .zip(&scaled[b])
                .enumerate()
                .map(|(i, ((sa, _), (sb, _)))| (*sa, *sb, slack(i)))
        };
        a != b && pairs().all(|(sa, sb, e)| sa <= sb + e) && pairs().any(|(sa, sb, e)| sa < sb - e)
    };
    let unbeaten: Vec<usize> = front
        .iter()
        .copied()
        .filter(|&b| !front.iter().any(|&a| decisively(a, b)))
        .collect();
    front.retain(|&b| !unbeaten.iter().any(|&a| decisively(a, b)));
    front.sort_unstable();
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_resolution_is_the_pareto_front() {
        let pts = vec![
            vec![1.0, 5.0],
            vec![2.0, 2.0],
            vec![3.0, 3.0],
            vec![5.0, 1.0],
        ];
        assert_eq!(resolved_front(&pts, &[]), non_dominated(&pts));
        assert_eq!(
            resolved_front(&pts, &[Resolution::Exact, Resolution::Absolute(0.0)]),
            non_dominated(&pts)
        );
    }

    #[test]
    fn designs_within_one_box_share_its_place() {
        // Three designs equal to 0.1 dB in both levels (exactly, two of them trade off and
        // one is dominated), and one a whole dB better in the second level.
        let pts = vec![
            vec![60.5064, 58.02],
            vec![60.5066, 58.01],
            vec![60.5067, 58.03],
            vec![61.0, 57.0],
        ];
        let eps = [Resolution::Absolute(0.1); 2];
        assert_eq!(non_dominated(&pts), vec![0, 1, 3]);
        // Of the box's two undominated members, 1 is nearer the corner (60.5, 58.0).
        assert_eq!(resolved_front(&pts, &eps), vec![1, 3]);
        // One design per box: the undominated member nearer the corner, whatever the order.
        let pts = vec![
            vec![60.509, 58.002],
            vec![60.501, 58.009],
            vec![60.5089, 58.0019],
        ];
        assert_eq!(resolved_front(&pts, &eps), vec![1]);
        let reversed: Vec<Vec<f64>> = pts.iter().rev().cloned().collect();
        assert_eq!(resolved_front(&reversed, &eps), vec![1]);
    }

    /// Laumanns et al. (2002), Theorem 1: every point is within one resolution of the box
    /// front in every objective; the box-edge pass (module doc) adds at most one more.
    #[test]
    fn every_point_is_within_one_resolution_of_the_front() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for m in [2usize, 3] {
            let pts: Vec<Vec<f64>> = (0..400)
                .map(|_| {
                    let x: Vec<f64> = (0..m).map(|_| rng.random::<f64>()).collect();
                    let s: f64 = x.iter().sum();
                    x.iter()
                        .map(|v| v / s + 0.05 * rng.random::<f64>())
                        .collect()
                })
                .collect();
            let eps = vec![Resolution::Absolute(0.03); m];
            let front = resolved_front(&pts, &eps);
            let exact = non_dominated(&pts);
            assert!(
                front.len() < exact.len(),
                "{} !< {}",
                front.len(),
                exact.len()
            );
            // Within one of the box front, and two of what is kept once box edges go.
            for p in &pts {
                assert!(front
                    .iter()
                    .any(|k| pts[*k].iter().zip(p).all(|(q, v)| *q <= v + 2.0 * 0.03)));
            }
            // No kept point dominates another.
            for a in &front {
                assert!(!front.iter().any(|b| dominates(&pts[*b], &pts[*a])));
            }
        }
    }

    #[test]
    fn a_grid_line_between_two_designs_does_not_keep_the_worse() {
        // The case study's patch designs (module doc): peak, total, effort (VA).
        let pts = vec![vec![60.477, 56.5, 0.0269], vec![60.507, 55.9, 0.00188]];
        let eps = [
            Resolution::Absolute(0.1),
            Resolution::Absolute(0.1),
            Resolution::Decibel(0.1),
        ];
        assert_eq!(non_dominated(&pts), vec![0, 1]);
        assert_eq!(resolved_front(&pts, &eps), vec![1]);
        // A real trade-off (0.3 dB better peak) keeps both.
        let pts = vec![vec![60.2, 56.5, 0.0269], vec![60.507, 55.9, 0.00188]];
        assert_eq!(resolved_front(&pts, &eps), vec![0, 1]);
    }

    #[test]
    fn decibel_resolution_compares_levels_of_a_power() {
        // 1.00 and 1.02 VA are 0.086 dB apart: one box at 0.1 dB; 1.05 VA (0.21 dB) is not.
        let pts = vec![vec![50.0, 1.02], vec![50.0, 1.00], vec![49.0, 1.05]];
        let eps = [Resolution::Absolute(0.1), Resolution::Decibel(0.1)];
        assert_eq!(resolved_front(&pts, &eps), vec![1, 2]);
    }
}
