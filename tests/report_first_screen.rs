//! The report's first screen and its warnings, on synthetic report data (fabricated
//! numbers: these check what the report says and where, not physics).

use dither_opt::report::data::{
    Decision, HardwareFigures, ReportData, Severity, Warning, WarningKind,
};
use dither_opt::report::document::{build, Block};
use dither_opt::report::first_screen::ANSWER_HEADING;
use dither_opt::report::warnings;

use super::report::fixtures::{full_data, KNEE};

const RUNNER_UP: &str = "wheel patches-0";

fn stack_hardware() -> HardwareFigures {
    HardwareFigures {
        actuator_kind: "rail stacks".into(),
        drive_kind: "fixed sine".into(),
        voltage_peak_v: 60.0,
        voltage_min_v: 40.0,
        voltage_range_v: [0.0, 100.0],
        peak_current_a: 12.5,
        current_limit_a: Some(20.0),
        reactive_power_va: 345.0,
        capacitance_f: 1.8e-4,
        elongation_peak_m: Some(7.6e-6),
        elongation_limit_m: Some(8e-6),
        temperature_rise_k: Some(12.0),
        temperature_rise_limit_k: Some(40.0),
    }
}

/// The fixture's run with a decision: the knee to build, a patch design beside it.
fn decided() -> ReportData {
    let mut data = full_data();
    for d in &mut data.designs {
        if d.name == KNEE {
            d.hardware = Some(stack_hardware());
        }
    }
    data.decision = Some(Decision {
        recommended: Some(KNEE.into()),
        basis: "the knee of the front".into(),
        runner_up: Some(RUNNER_UP.into()),
        candidates: Vec::new(),
    });
    data.limitations = vec!["The contact stays above a sleeper.".into()];
    data
}

/// The blocks of the first section: from its heading to the next section's.
fn first_section(data: &ReportData) -> Vec<Block> {
    let warnings = warnings::all_warnings(data);
    let doc = build(data, &[], &warnings);
    let mut blocks = doc.blocks.into_iter();
    let first = blocks.next();
    assert_eq!(
        first,
        Some(Block::Heading {
            level: 2,
            text: ANSWER_HEADING.into()
        }),
        "the report opens with the answer"
    );
    blocks
        .take_while(|b| !matches!(b, Block::Heading { level: 2, .. }))
        .collect()
}

fn text_of(blocks: &[Block]) -> String {
    blocks
        .iter()
        .map(|b| match b {
            Block::Paragraph(t) | Block::Answer(t) => t.clone(),
            Block::List(items) | Block::Contents(items) => items.join("\n"),
            Block::Table { headers, rows } => {
                let mut t = headers.join(" | ");
                for r in rows {
                    t.push('\n');
                    t.push_str(&r.join(" | "));
                }
                t
            }
            other => format!("{other:?}"),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_first_section_names_the_recommended_design_with_its_figures() {
    let data = decided();
    let section = first_section(&data);
    let answer = section
        .iter()
        .find_map(|b| match b {
            Block::Answer(t) => Some(t.clone()),
            _ => None,
        })
        .expect("an answer block");
    // The design, its drive and what the listener gains against no control (fixture:
    // baseline 118.0 / 120.0 dB, the knee 85.0 / 95.5 dB).
    for expected in [
        "Build",
        KNEE,
        "fixed sine",
        "V0 = 10 V",
        "f0 = 10000 Hz",
        "118.0 dB → 85.0 dB (-33.0 dB)",
        "120.0 dB → 95.5 dB (-24.5 dB)",
    ] {
        assert!(answer.contains(expected), "{expected:?} not in {answer:?}");
    }
    let text = text_of(&section);
    // The hardware against its limits, in the units an engineer buys by.
    for expected in [
        "0.0076 mm of 0.008 mm (95 %)",
        "12.5 A of 20 A (62 %)",
        "345 VA",
        "40 V to 60 V (0 V to 100 V)",
        "12 K of 40 K (30 %)",
        RUNNER_UP,
        "The contact stays above a sleeper.",
        "Warnings:",
    ] {
        assert!(
            text.contains(expected),
            "{expected:?} not in the first section:\n{text}"
        );
    }
    assert!(
        section
            .iter()
            .any(|b| matches!(b, Block::Contents(h) if h.iter().any(|s| s == "Warnings"))),
        "the first section links to the rest"
    );
}

#[test]
fn nothing_better_than_no_control_reads_as_buy_nothing() {
    let mut data = decided();
    data.decision = Some(Decision {
        recommended: None,
        basis: "nothing found is quieter than no control".into(),
        runner_up: None,
        candidates: vec![KNEE.into(), RUNNER_UP.into()],
    });
    let section = first_section(&data);
    let text = text_of(&section);
    assert!(text.contains("Buy nothing"), "{text}");
    assert!(!text.contains("Build "), "{text}");
    // The candidates are shown beside no control, so the reader sees how far any came.
    assert!(text.contains(KNEE) && text.contains(RUNNER_UP), "{text}");
}

#[test]
fn a_gain_below_a_decibel_is_said_to_be_hard_to_hear() {
    let mut data = decided();
    for d in &mut data.designs {
        if d.name == KNEE {
            d.peak_spl_db = 117.6;
            d.total_spl_db = 119.8;
        }
    }
    let text = text_of(&first_section(&data));
    assert!(text.contains("Neither level falls by 1 dB"), "{text}");
}

#[test]
fn warnings_are_grouped_by_severity_and_repeated_flags_counted() {
    let mut list: Vec<Warning> = (0..20)
        .map(|i| Warning {
            kind: WarningKind::Flip,
            message: format!("flip {i}"),
        })
        .collect();
    list.push(Warning {
        kind: WarningKind::LimitViolated,
        message: "design x violates the stack_elongation limit".into(),
    });
    list.push(Warning {
        kind: WarningKind::Other,
        message: "wheel: modes left out".into(),
    });
    assert_eq!(
        warnings::counts(&list).as_deref(),
        Some("1 serious, 20 cautions, 1 note")
    );
    let blocks = warnings::blocks(&list);
    let lists: Vec<&Vec<String>> = blocks
        .iter()
        .filter_map(|b| match b {
            Block::List(items) => Some(items),
            _ => None,
        })
        .collect();
    assert_eq!(lists.len(), 3, "one list per severity: {blocks:?}");
    assert!(lists[0][0].contains("violates"), "serious first: {lists:?}");
    assert_eq!(lists[1].len(), 1, "twenty flips are one line: {lists:?}");
    assert!(lists[1][0].contains("20 flags"), "{lists:?}");
    assert_eq!(WarningKind::Flip.severity(), Severity::Caution);
}
