//! `[track] contact_position = "bay_average"`: the rail's point receptance averaged over the
//! contact's positions in one sleeper bay (src/track/bay.rs, MODEL.md Sec 5), and the
//! squeal's growth over the bay (src/model/bay.rs).

use dither_opt::model::bay::squeal_over_bay;
use dither_opt::problem::track::TrackInput;
use dither_opt::track::bay::{bay_intervals, half_bay_rule, BAY_TOLERANCE};
use dither_opt::track::{
    log_grid, ContactPosition, Direction, RailFe, RailPoint, RailSection, Receptance, TrackModel,
};
use nalgebra::Complex;

use crate::problem_edits::{assert_error_at, replace_in_entry, replace_line};

/// Frequencies of the checks: the rail's lateral mode (140 Hz) and the squeal (350 Hz), the
/// lateral and vertical pinned-pinned resonances (about 470 Hz and 1 kHz, where the
/// receptance changes most along the bay) and two above them.
const CHECK_HZ: [f64; 7] = [100.0, 140.0, 350.0, 470.0, 1000.0, 2000.0, 3000.0];

fn both_directions(input: &TrackInput, top_hz: f64) -> [RailFe; 2] {
    [
        RailFe::from_input(input, Direction::Vertical(input.vertical), top_hz)
            .expect("UIC60 is built in"),
        RailFe::from_input(input, Direction::Lateral(input.lateral), top_hz)
            .expect("UIC60 is built in"),
    ]
}

/// The half-bay Simpson rule's weights sum to one and integrate cubics exactly: its mean of
/// x^k over [0, 1/2] is (1/2)^k / (k + 1) for k <= 3 (Simpson's degree of exactness), and
/// not for k = 4, whose error is -(b - a) h⁴ f''''/180 (Abramowitz & Stegun 25.4.5).
#[test]
fn half_bay_rule_is_composite_simpson() {
    for intervals in [2, 8, 60] {
        let rule = half_bay_rule(intervals);
        assert_eq!(rule.len(), intervals + 1);
        assert_eq!(rule[0].0, 0.0);
        assert!((rule[intervals].0 - 0.5).abs() < 1e-15);
        for k in 0..=4 {
            let mean: f64 = rule.iter().map(|(x, w)| w * x.powi(k)).sum();
            let exact = 0.5f64.powi(k) / f64::from(k + 1);
            let h = 0.5 / intervals as f64;
            // The mean over the half bay: the error divided by its length 1/2.
            let simpson_error = h.powi(4) * 24.0 / 180.0;
            if k <= 3 {
                assert!((mean - exact).abs() < 1e-15, "x^{k}: {mean} vs {exact}");
            } else {
                assert!(
                    ((mean - exact) - simpson_error).abs() < 1e-12 * exact,
                    "x^4 with {intervals} intervals: error {} vs {simpson_error}",
                    mean - exact
                );
            }
        }
    }
}

/// (a) The model's bay average (Simpson over every FE node of the half bay, from the two
/// sweeps) against the plain mean of 64 positions over the whole bay, each solved on its
/// own ([`RailFe::transfer_matrix`], a linear solve per position). The mesh is aligned
/// (32 elements per half bay, so both sets of positions are nodes of the same elements),
/// so they differ only by their quadratures. The whole-bay trapezoid rule on a periodic
/// function with slope jumps at the sleepers (the Timoshenko point receptance's kink) errs
/// by -(h²/6) H'(0+) in x/L (Euler-Maclaurin: (h²/12)(f'(1-) - f'(0+)) with f'(1-) =
/// -f'(0+) by symmetry); Simpson's error is bounded by its change from half the
/// intervals. The tolerance is twice their sum. Agreement also checks the symmetry that
/// lets the model average over half a bay only.
#[test]
fn bay_average_equals_mean_of_dense_positions() {
    let input = TrackInput::paper_case_study();
    for mut fe in both_directions(&input, 3000.0) {
        fe.elements_per_half_bay = 32;
        let intervals = bay_intervals(&fe);
        assert_eq!(intervals, 32);
        let average = fe
            .bay_average_receptance(&CHECK_HZ, intervals)
            .expect("solves");
        let coarse = fe
            .bay_average_receptance(&CHECK_HZ, intervals / 2)
            .expect("solves");
        let dense = 64;
        let points: Vec<RailPoint> = (0..dense)
            .map(|k| RailPoint::free(fe.sleeper_spacing * k as f64 / dense as f64))
            .collect();
        let mut above = fe.clone();
        above.contact = ContactPosition::AboveSleeper;
        let matrix = above.transfer_matrix(&CHECK_HZ, &points).expect("solves");
        let h = 1.0 / dense as f64;
        for (f, &freq) in CHECK_HZ.iter().enumerate() {
            let samples: Vec<Complex<f64>> = (0..dense).map(|k| matrix.at(f, k, k)).collect();
            let mean = samples.iter().sum::<Complex<f64>>() / dense as f64;
            let slope_at_sleeper = (samples[1] - samples[0]) / h;
            let trapezoid = (slope_at_sleeper * (h * h / 6.0)).norm();
            let simpson = (average.values[f] - coarse.values[f]).norm();
            let tolerance = 2.0 * (trapezoid + simpson) + 1e-10 * mean.norm();
            let diff = (average.values[f] - mean).norm();
            eprintln!(
                "{freq:6.0} Hz: |average - mean of 64| / |H| = {:.2e}, tolerance {:.2e}",
                diff / mean.norm(),
                tolerance / mean.norm()
            );
            assert!(diff <= tolerance, "{freq} Hz: {diff:.3e} > {tolerance:.3e}");
        }
    }
}

/// (b) Symmetry about mid-span: H(x) = H(L - x). Each support is mirror-symmetric and the
/// supports are periodic, so the rail is symmetric about every mid-span; the FE of a
/// contact at x and the one at L - x are mirror images (the same segments, elements and
/// far chains in reverse order), so the two agree to round-off (1e-9 relative: the
/// condensation of 256 bays loses a few digits at the pinned-pinned resonances).
#[test]
fn point_receptance_is_symmetric_about_midspan() {
    let input = TrackInput::paper_case_study();
    for fe in both_directions(&input, 3000.0) {
        for x in [0.1, 0.23, 0.37] {
            let h = fe
                .point_receptances_at(&CHECK_HZ, &[x])
                .expect("solves")
                .remove(0);
            let mirrored = fe
                .point_receptances_at(&CHECK_HZ, &[1.0 - x])
                .expect("solves")
                .remove(0);
            for (i, freq) in CHECK_HZ.iter().enumerate() {
                let scale = h.values[i].norm();
                let mirror = (h.values[i] - mirrored.values[i]).norm() / scale;
                assert!(mirror < 1e-9, "x/L {x}, {freq} Hz: {mirror:.2e}");
            }
        }
        // The position matters where the test above is not trivial: at the pinned-pinned
        // resonances the mid-span receptance differs from the one above a sleeper.
        let ends = fe
            .point_receptances_at(&[470.0, 1000.0], &[0.0, 0.5])
            .expect("solves");
        let change = (ends[0].values[0] - ends[1].values[0]).norm() / ends[1].values[0].norm()
            + (ends[0].values[1] - ends[1].values[1]).norm() / ends[1].values[1].norm();
        assert!(change > 0.3, "{change}");
    }
}

/// (c) On a continuous foundation (the supports smeared, stiffness / L per metre) the
/// position in the bay cannot matter: the average equals the point receptance (the FE of
/// `RailFe::solve` with the same elements) to round-off, 1e-5 (the near-rigid shear,
/// κ = 1e4, makes the elements ill-conditioned: the two solutions of the same FE, sweeps and
/// solve, already differ by up to 1.4e-6 at x = 0; on the discrete supports the position
/// changes the receptance by about 1 % at 100 Hz), and the closed form of an infinite
/// Euler-Bernoulli beam on a Winkler foundation, H = 1 / (8 EI β³) with β⁴ = (s − ρAω²) /
/// (4EI) (Hetényi 1946; as tests/track_winkler.rs), within its 3 %, below the foundation's
/// cut-on (about 175 Hz), where the far ends' echoes are gone.
#[test]
fn smeared_support_average_equals_point_value() {
    let mut input = TrackInput::paper_case_study();
    input.material.loss_factor = 0.0;
    let mut section = RailSection::uic60();
    section.shear_coefficient_vertical = 1e4;
    input.section = Some(section);
    let support = input.vertical;
    let mut fe = RailFe::from_input(&input, Direction::Vertical(support), 2000.0)
        .expect("UIC60 is built in");
    fe.smeared = true;
    fe.contact = ContactPosition::AboveSleeper;
    fe.elements_per_half_bay = 8;
    let grid = log_grid(10.0, 150.0, 20);
    let average = fe
        .bay_average_receptance(&grid, bay_intervals(&fe))
        .expect("solves");
    let point = fe.solve(&grid).expect("solves").point();
    let s = RailSection::uic60();
    let ei = input.material.young_modulus * s.second_moment_vertical;
    let rho_a = input.material.density * s.area;
    for (i, f) in grid.iter().enumerate() {
        let same = (average.values[i] - point[i]).norm() / point[i].norm();
        assert!(same < 1e-5, "{f:.1} Hz: {same:.2e}");
        let omega = std::f64::consts::TAU * f;
        let per_length = support.dynamic_stiffness(omega, omega) / input.sleeper_spacing;
        let beta =
            ((per_length - Complex::new(rho_a * omega * omega, 0.0)) / (4.0 * ei)).powf(0.25);
        let exact = Complex::new(1.0, 0.0) / (8.0 * ei * beta.powi(3));
        let err = (average.values[i].norm() / exact.norm() - 1.0).abs();
        assert!(err < 0.03, "{f:.1} Hz: {err:.4}");
    }
}

/// The model's rule has converged: on the case study's track, band and grid (50 Hz -
/// 20 kHz, 400 points), Simpson on every other node (the same FE) changes the average by
/// less than `BAY_TOLERANCE`, and the two sweeps give the linear solves' point receptances
/// to round-off (1e-10).
#[test]
fn bay_average_converges_and_sweeps_match_solves() {
    let input = TrackInput::paper_case_study();
    let top = 20_000.0;
    let grid = log_grid(50.0, top, input.model.frequency_points);
    for fe in both_directions(&input, top) {
        let m = bay_intervals(&fe);
        let fine = fe.bay_average_receptance(&grid, m).expect("solves");
        let half = fe.bay_average_receptance(&grid, m / 2).expect("solves");
        for (i, freq) in grid.iter().enumerate() {
            let change = (fine.values[i] - half.values[i]).norm() / fine.values[i].norm();
            assert!(change < BAY_TOLERANCE, "{freq} Hz: {change:.2e}");
        }
        let points: Vec<RailPoint> = [0.0, 0.07, 0.3, 0.41]
            .iter()
            .map(|&x| RailPoint::free(x))
            .collect();
        let mut above = fe.clone();
        above.contact = ContactPosition::AboveSleeper;
        let swept = above.point_receptances(&grid, &points).expect("solves");
        let solved = above.transfer_matrix(&grid, &points).expect("solves");
        for (k, r) in swept.iter().enumerate() {
            for (i, freq) in grid.iter().enumerate() {
                let e = (r.values[i] - solved.at(i, k, k)).norm() / solved.at(i, k, k).norm();
                assert!(e < 1e-10, "point {k}, {freq} Hz: {e:.2e}");
            }
        }
    }
}

fn max_relative_difference(a: &Receptance, b: &[Complex<f64>]) -> f64 {
    a.values
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm() / y.norm())
        .fold(0.0, f64::max)
}

/// The track built with `"bay_average"` fits the averaged receptance (passively, within the
/// fit's usual error), while `"above_sleeper"` and `"midspan"` still fit the FE's point
/// receptance unchanged. Cut-down band and grid (50 Hz - 2 kHz, 120 points).
#[test]
fn bay_average_track_fits_the_average() {
    let mut input = TrackInput::paper_case_study();
    input.model.frequency_points = 120;
    let band = [50.0, 2000.0];
    let grid = log_grid(band[0], band[1], 120);
    for position in [ContactPosition::AboveSleeper, ContactPosition::Midspan] {
        input.contact_position = position;
        let model = TrackModel::build(&input, None, band, None).expect("builds");
        let [v, l] = both_directions(&input, band[1]);
        assert_eq!(
            model.vertical_receptance.values,
            v.solve(&grid).expect("solves").point()
        );
        assert_eq!(
            model.lateral_receptance.values,
            l.solve(&grid).expect("solves").point()
        );
    }
    input.contact_position = ContactPosition::BayAverage;
    let model = TrackModel::build(&input, None, band, None).expect("builds");
    let [v, l] = both_directions(&input, band[1]);
    let v_avg = v
        .bay_average_receptance(&grid, bay_intervals(&v))
        .expect("solves");
    let l_avg = l
        .bay_average_receptance(&grid, bay_intervals(&l))
        .expect("solves");
    assert_eq!(model.vertical_receptance, v_avg);
    assert_eq!(model.lateral_receptance, l_avg);
    // Not the frozen receptance of either end of the bay.
    let above = v.solve(&grid).expect("solves").point();
    assert!(max_relative_difference(&v_avg, &above) > 0.3);
    for (name, report, fitted) in [
        ("vertical", &model.report.vertical, &model.vertical),
        ("lateral", &model.report.lateral, &model.lateral),
    ] {
        eprintln!(
            "{name}: {} terms, {:.2} dB above 100 Hz",
            report.order, report.max_error_db_above_100_hz
        );
        assert!(
            report.min_normalised_mobility_real >= 0.0,
            "{name} not passive"
        );
        assert!(fitted
            .terms
            .iter()
            .all(|t| t.residue >= 0.0 && t.damping_ratio > 0.0));
        assert!(report.max_error_db_above_100_hz < 1.5, "{name}");
    }
}

/// A misspelt value is reported at its key and line with the nearest allowed one; the bay
/// average with a rail stack away from the contact is refused at the key.
#[test]
fn bad_contact_position_names_its_key() {
    assert_error_at(
        replace_line("contact_position = ", "contact_position = \"bay_averge\""),
        "contact_position = \"bay_averge\"",
        "track.contact_position",
        "did you mean `bay_average`?",
    );
    let bay_with_row = |text: &str| {
        let text = replace_line("contact_position = ", "contact_position = \"bay_average\"")(text);
        replace_in_entry(0, "distance_from_contact", "distance_from_contact = 0.3")(&text)
    };
    assert_error_at(
        bay_with_row,
        "contact_position = \"bay_average\"",
        "track.contact_position",
        "rail stacks away from the contact",
    );
    let accepted = crate::problem_edits::load_edited(replace_line(
        "contact_position = ",
        "contact_position = \"bay_average\"",
    ))
    .expect("bay_average with the stack at the contact loads");
    assert_eq!(
        accepted.problem.track.contact_position,
        ContactPosition::BayAverage
    );
}

/// The squeal over the bay on the cut-down case study: the frozen ends are the tracks
/// `"above_sleeper"` and `"midspan"` build (the same position from another FE layout, so
/// equal within the fit's scatter), and the averaged receptance's growth rate lies within
/// the frozen positions' range: to first order in the rail's receptance the wheel mode's
/// eigenvalue shift is linear in it, and an average of the frozen shifts lies within them.
#[test]
fn squeal_over_bay_on_cut_down_case_study() {
    let model = &*crate::shared::CUT_DOWN;
    let mode = model
        .wheel
        .modes
        .iter()
        .position(|m| m.nodal_diameters == 2 && m.nodal_circles == 0)
        .expect("a (2,0) mode");
    let bay = squeal_over_bay(model, mode, 4)
        .expect("builds")
        .expect("FE track");
    assert_eq!(bay.frozen.len(), 5);
    assert!((bay.weights.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    let rate = |p: &dither_opt::model::bay::PositionStability| {
        p.squeal.as_ref().expect("(2,0) found").growth_rate
    };
    let own = model.stability();
    let own_two_zero = own
        .eigenvalues
        .iter()
        .filter(|e| e.wheel_mode == Some(mode) && e.wheel_share >= 0.5)
        .map(|e| e.growth_rate)
        .collect::<Vec<_>>();
    assert!(
        own_two_zero.contains(&rate(&bay.layouts[0])),
        "above_sleeper is the model's own"
    );
    let ((low, _), (high, _)) = bay.growth_range().expect("found everywhere");
    let scatter = (rate(&bay.layouts[0]) - rate(&bay.frozen[0]))
        .abs()
        .max((rate(&bay.layouts[1]) - rate(&bay.frozen[4])).abs());
    let averaged = rate(&bay.averaged);
    eprintln!(
        "(2,0): frozen {low:.2} .. {high:.2} 1/s, mean {:.2}, averaged {averaged:.2}, fit scatter {scatter:.2}",
        bay.mean_growth().expect("mean")
    );
    assert!(scatter < 0.5 * (high - low).max(1.0), "scatter {scatter}");
    assert!(
        averaged > low - scatter && averaged < high + scatter,
        "averaged {averaged} outside [{low}, {high}]"
    );
}
