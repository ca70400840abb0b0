//! `dither-opt run` finishes or leaves nothing half-done: Ctrl-C in any phase (by the phase
//! hook and by real SIGINTs), the staging dirs of killed writers, corrupt checkpoints,
//! unusable and locked output dirs, the replacement of a result set, the schema of
//! report-data.json, the recorded thread count, `--budget 0` and failed evaluations.
//!
//! One cut-down case study serves every test: the rail stack alone, no robust set, the
//! fixed receiver, 0.1 s simulations at 50 kHz, a coarse wheel and track, six evaluations;
//! a run costs about two seconds on one thread. One complete run (sweeps, a one-factor
//! sensitivity study, margins) is made once and copied where a previous result set is
//! needed.

use std::collections::BTreeSet;
use std::fs;
use std::path::PathBuf;
use std::process::Stdio;
use std::time::{Duration, Instant};

use dither_opt::interrupt::Interrupt;
use dither_opt::optimise::checkpoint::CheckpointError;
use dither_opt::optimise::{optimise, test_problems, CheckpointOptions, OptimiseError};
use dither_opt::optimise::{RunOptions, Settings};
use dither_opt::report::output::OutputDir;
use dither_opt::report::{OutputLock, ReportError};

pub(crate) mod fixture;

use fixture::{
    assert_no_writer_left, copy_of_full_run, dead_pid, dither_opt, edit, exit_code, json, names,
    phases, run, sigint, stderr, stderr_lines, wait_for, write_problem, FULL_RUN, INTERRUPTED,
    PROBLEM,
};

#[test]
fn an_interrupt_at_a_phase_writes_the_completed_phases_and_exits_130() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    copy_of_full_run(&out);
    let o = run(
        &FULL_RUN.problem,
        &out,
        &[
            "--sensitivity-factors",
            "mu_static",
            "--interrupt-at",
            "sweeps",
        ],
    );
    assert_eq!(o.status.code(), Some(INTERRUPTED), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("skipped: sweeps, sensitivity, margins"),
        "{}",
        stderr(&o)
    );
    let record = json(&out.join("run.json"));
    assert_eq!(record["interrupted"], true);
    let states = phases(&record);
    for (phase, state) in [
        ("model", "done"),
        ("search", "done"),
        ("designs", "done"),
        ("sweeps", "skipped"),
        ("sensitivity", "skipped"),
        ("margins", "skipped"),
        ("report", "done"),
    ] {
        assert!(
            states.contains(&(phase.to_string(), state.to_string())),
            "{phase} is not {state}: {states:?}"
        );
    }
    // The search's result is there; nothing of the skipped phases, not even the previous
    // run's sweeps and tornado.
    let present = names(&out);
    for kept in ["report.html", "report.md", "evaluations.csv", "pareto.json"] {
        assert!(present.contains(kept), "{kept} missing");
    }
    for gone in ["sweep-0-V0.svg", "tornado.svg", "sensitivity.csv"] {
        assert!(!present.contains(gone), "{gone} of the previous run kept");
    }
    let md = fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(md.contains("interrupted (Ctrl-C) in phase sweeps"), "{md}");
    assert!(md.contains("sweeps: skipped: interrupted"));
    assert_no_writer_left(&out);
    assert!(
        !present.contains(".checkpoint"),
        "a finished search keeps no checkpoint"
    );

    // Before the model is built there is nothing to write: the dir is not even created.
    let fresh = tmp.path().join("fresh");
    let o = run(&FULL_RUN.problem, &fresh, &["--interrupt-at", "model"]);
    assert_eq!(o.status.code(), Some(INTERRUPTED), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing written"), "{}", stderr(&o));
    assert!(!fresh.exists(), "{:?}", names(&fresh));
}

#[test]
fn an_abort_at_the_report_removes_the_staged_set_and_keeps_the_previous() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    copy_of_full_run(&out);
    let before = names(&out);
    let data = fs::read(out.join("report-data.json")).expect("data");
    let o = run(
        &FULL_RUN.problem,
        &out,
        &["--no-sweeps", "--no-sensitivity", "--abort-at", "report"],
    );
    assert_eq!(o.status.code(), Some(INTERRUPTED), "{}", stderr(&o));
    assert!(stderr(&o).contains("aborted"), "{}", stderr(&o));
    // The previous result set, whole, and the finished search's checkpoint (whole, for
    // --resume: a run aborted after its search need not search again).
    let mut after = names(&out);
    assert!(after.remove(".checkpoint"), "{after:?}");
    assert_eq!(after, before, "the previous result set, whole");
    assert_eq!(fs::read(out.join("report-data.json")).expect("data"), data);
}

#[test]
fn a_sigint_stops_the_search_between_evaluations_and_keeps_its_checkpoint() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let problem = write_problem(tmp.path(), &PROBLEM);
    let out = tmp.path().join("out");
    let mut child = dither_opt()
        .arg("-v")
        .arg("run")
        .arg(&problem)
        .args(["--threads", "1", "--budget", "200", "--no-sweeps", "--out"])
        .arg(&out)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .expect("spawn");
    let lines = stderr_lines(&mut child);
    // The start is done; the next batches take seconds more.
    wait_for(&lines, "batch 0:");
    sigint(&child);
    assert_eq!(exit_code(&mut child), INTERRUPTED);
    let said: Vec<String> = lines.iter().collect();
    assert!(
        said.iter()
            .any(|l| l.contains("interrupted (Ctrl-C) in phase search")
                && l.contains("skipped: designs, sensitivity, margins")
                && l.contains("--resume")),
        "{said:?}"
    );
    let record = json(&out.join("run.json"));
    assert_eq!(record["interrupted"], true);
    assert!(phases(&record).contains(&("search".into(), "partial".into())));
    let evaluations = fs::read_to_string(out.join("evaluations.csv")).expect("csv");
    let n = evaluations.lines().count() - 1;
    assert!(n > 0 && n < 200, "{n} evaluations");
    let checkpoints = names(&out.join(".checkpoint"));
    assert_eq!(checkpoints.len(), 1, "{checkpoints:?}");
    assert!(checkpoints.iter().all(|c| c.ends_with(".arg")));
    assert_no_writer_left(&out);
}

#[test]
fn a_second_sigint_aborts_at_once_and_writes_nothing() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    copy_of_full_run(&out);
    let before = names(&out);
    let mut child = dither_opt()
        .arg("run")
        .arg(&FULL_RUN.problem)
        .args(["--threads", "1", "--out"])
        .arg(&out)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .expect("spawn");
    let lines = stderr_lines(&mut child);
    wait_for(&lines, "building the model");
    let sent = Instant::now();
    sigint(&child);
    wait_for(&lines, "interrupt: stopping at the next safe point");
    sigint(&child);
    assert_eq!(exit_code(&mut child), INTERRUPTED);
    let said: Vec<String> = lines.iter().collect();
    assert!(said.iter().any(|l| l.contains("aborted")), "{said:?}");
    // Within the model build, which alone takes longer than a second.
    assert!(sent.elapsed() < Duration::from_secs(5));
    assert_eq!(names(&out), before);
}

#[test]
fn staging_dirs_of_dead_processes_are_removed() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    let dead = dir.join(format!(".staging-{}-0", dead_pid()));
    fs::create_dir(&dead).expect("dead staging");
    fs::write(dead.join("report.html"), "half").expect("half-written");
    // This process runs: its staging dir stays.
    let live = dir.join(format!(".staging-{}-999999", std::process::id()));
    fs::create_dir(&live).expect("live staging");
    let out = OutputDir::create(dir).expect("create");
    assert!(!dead.exists(), "the dead writer's staging dir is removed");
    assert!(live.exists(), "a live writer's staging dir is kept");
    assert!(out.stale_staging_left().is_empty());
    drop(out);
    fs::remove_dir(&live).expect("cleanup");
    assert_eq!(names(dir), BTreeSet::new());
}

#[test]
fn a_truncated_or_altered_checkpoint_is_refused_naming_the_file() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let problem = test_problems::bnh();
    let options = |stop: Option<Interrupt>| {
        let mut settings = Settings::default();
        settings.limits.max_evaluations = 150;
        RunOptions {
            settings,
            stop: stop.clone(),
            checkpoint: Some(CheckpointOptions {
                directory: tmp.path().to_path_buf(),
                problem_hash: "bnh".into(),
            }),
            progress: Some(Box::new(move |p| {
                if p.batch >= 3 {
                    if let Some(s) = &stop {
                        s.request();
                    }
                }
            })),
        }
    };
    optimise(&problem, options(Some(Interrupt::new()))).expect("interrupted run");
    let files: Vec<PathBuf> = names(tmp.path())
        .into_iter()
        .map(|n| tmp.path().join(n))
        .collect();
    assert_eq!(files.len(), 1, "one checkpoint: {files:?}");
    let file = &files[0];
    let bytes = fs::read(file).expect("checkpoint");
    let mut flipped = bytes.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 0x01;
    for (damage, damaged, what) in [
        ("truncated", bytes[..bytes.len() / 2].to_vec(), "truncated"),
        ("bit-flipped", flipped, "SHA-256"),
    ] {
        fs::write(file, &damaged).expect("damage");
        match optimise(&problem, options(None)) {
            Err(OptimiseError::Checkpoint(e @ CheckpointError::Corrupt { .. })) => {
                let message = e.to_string();
                assert!(message.contains(&file.display().to_string()), "{message}");
                assert!(message.contains(what), "{damage}: {message}");
            }
            other => panic!(
                "{damage} checkpoint: {:?}",
                other.map(|r| r.evaluations.len())
            ),
        }
    }

    // The command line refuses it before any work, naming the file and what to do.
    let out = tmp.path().join("out");
    let checkpoint = out
        .join(".checkpoint")
        .join("optimiser-0123456789abcdef.arg");
    fs::create_dir_all(checkpoint.parent().expect("dir")).expect("dir");
    fs::write(&checkpoint, &bytes[..bytes.len() - 1]).expect("truncated");
    let problem = write_problem(tmp.path(), &PROBLEM);
    let o = run(&problem, &out, &["--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains(&checkpoint.display().to_string()), "{e}");
    assert!(
        e.contains("without --resume") && !e.contains("building the model"),
        "{e}"
    );
}

#[test]
fn an_output_location_that_cannot_hold_results_is_refused_before_any_work() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let problem = write_problem(tmp.path(), &PROBLEM);
    let file = tmp.path().join("a-file");
    fs::write(&file, "not a dir").expect("file");
    for (out, named) in [
        (file.clone(), file.clone()),
        (file.join("sub"), file.clone()),
    ] {
        let started = Instant::now();
        let o = run(&problem, &out, &[]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(&named.display().to_string()), "{e}");
        assert!(e.contains("is a file"), "{e}");
        assert!(
            !e.contains("building the model"),
            "refused only after work: {e}"
        );
        assert!(started.elapsed() < Duration::from_secs(2));
    }
    assert_eq!(fs::read_to_string(&file).expect("file"), "not a dir");
}

#[test]
fn a_rerun_replaces_the_previous_result_set_and_report_keeps_the_wavs() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    copy_of_full_run(&out);
    assert!(names(&out).contains("tornado.svg") && names(&out).contains("sweep-1-f0.png"));
    // A file of the user's, which no run wrote: never touched.
    fs::write(out.join("notes.txt"), "mine").expect("notes");
    let o = run(
        &FULL_RUN.problem,
        &out,
        &["-q", "--no-sweeps", "--no-sensitivity"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let present = names(&out);
    for stale in ["tornado.svg", "tornado.png", "sensitivity.csv"] {
        assert!(!present.contains(stale), "{stale} of the previous run kept");
    }
    assert!(
        !present.iter().any(|n| n.starts_with("sweep-")),
        "{present:?}"
    );
    assert!(present.contains("notes.txt"));
    let manifest = json(&out.join(".manifest.json"));
    let listed: BTreeSet<String> = manifest["files"]
        .as_array()
        .expect("files")
        .iter()
        .map(|f| f.as_str().expect("name").to_string())
        .collect();
    let visible: BTreeSet<String> = present
        .iter()
        .filter(|n| !n.starts_with('.') && *n != "notes.txt")
        .cloned()
        .collect();
    assert_eq!(listed, visible);
    let data = json(&out.join("report-data.json"));
    assert_eq!(data["sweeps"].as_array().map(Vec::len), Some(0));

    // `report DIR` rebuilds the report and keeps the run's WAVs and raw tables.
    fs::remove_file(out.join("report.html")).expect("remove");
    let o = dither_opt()
        .arg("report")
        .arg(&out)
        .output()
        .expect("report");
    assert!(o.status.success(), "{}", stderr(&o));
    let after = names(&out);
    for kept in [
        "report.html",
        "baseline.wav",
        "evaluations.csv",
        "pareto.json",
    ] {
        assert!(after.contains(kept), "{kept} missing after report");
    }
    assert_eq!(
        json(&out.join(".manifest.json"))["files"],
        manifest["files"]
    );
    assert_no_writer_left(&out);
}

#[test]
fn a_second_writer_of_an_output_dir_is_refused_and_a_dead_ones_lock_taken_over() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    fs::create_dir(&out).expect("out");
    // A run going on: this test's own process holds the lock.
    let me = std::process::id();
    fs::write(out.join(".lock"), format!("{me}\n")).expect("lock");
    let problem = write_problem(tmp.path(), &PROBLEM);
    let o = run(&problem, &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains(&out.display().to_string()) && e.contains(&format!("pid {me}")),
        "{e}"
    );
    assert!(!e.contains("building the model"), "{e}");
    assert_eq!(names(&out), BTreeSet::from([".lock".to_string()]));
    assert_eq!(
        fs::read_to_string(out.join(".lock")).expect("lock"),
        format!("{me}\n")
    );

    // In one process too: the second acquirer is refused.
    let other = tmp.path().join("other");
    let held = OutputLock::acquire(&other).expect("first");
    match OutputLock::acquire(&other) {
        Err(ReportError::Locked { owner, .. }) => assert_eq!(owner, Some(me)),
        other => panic!("second lock: {other:?}"),
    }
    drop(held);
    assert!(
        !other.exists(),
        "an unused dir the lock created is removed again"
    );

    // The lock of a process that no longer runs is stale: `report DIR` takes it over.
    let run_dir = tmp.path().join("run");
    copy_of_full_run(&run_dir);
    fs::write(run_dir.join(".lock"), format!("{}\n", dead_pid())).expect("stale lock");
    let o = dither_opt()
        .arg("report")
        .arg(&run_dir)
        .output()
        .expect("report");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_no_writer_left(&run_dir);
}

#[test]
fn report_refuses_data_without_its_schema_before_writing() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    copy_of_full_run(&out);
    let html = fs::read(out.join("report.html")).expect("html");
    let data_file = out.join("report-data.json");
    for (text, says) in [
        (r#"{"hello": 1}"#, "no schema_version"),
        (
            r#"{"schema_version": 99, "tool_version": "9.9.9"}"#,
            "schema version 99 (written by dither-opt 9.9.9)",
        ),
        ("[1, 2]", "expected a JSON object"),
    ] {
        fs::write(&data_file, text).expect("data");
        let o = dither_opt()
            .arg("report")
            .arg(&out)
            .output()
            .expect("report");
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(&data_file.display().to_string()) && e.contains(says),
            "{e}"
        );
        assert_eq!(fs::read(out.join("report.html")).expect("html"), html);
        assert_no_writer_left(&out);
    }
    // The data a run wrote carry both.
    let stored = json(&FULL_RUN.out.join("report-data.json"));
    assert_eq!(stored["schema_version"], 1);
    assert_eq!(stored["tool_version"], env!("CARGO_PKG_VERSION"));
}

#[test]
fn the_record_holds_the_pools_thread_count() {
    // The full run's process had a default pool of three threads and ran on one.
    let record = json(&FULL_RUN.out.join("run.json"));
    assert_eq!(record["threads"], 1);
    assert_eq!(record["interrupted"], false);
    let md = fs::read_to_string(FULL_RUN.out.join("report.md")).expect("md");
    assert!(md.contains("| threads | 1 |"), "{md}");
}

#[test]
fn a_budget_of_zero_is_refused_as_max_evaluations_zero_is() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let problem = write_problem(tmp.path(), &PROBLEM);
    let out = tmp.path().join("out");
    let o = run(&problem, &out, &["--budget", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("--budget") && e.contains("at least 1"), "{e}");
    assert!(!out.exists());
    let zero = edit(&PROBLEM, "max_evaluations = 6 ", "max_evaluations = 0 ");
    let o = run(&write_problem(tmp.path(), &zero), &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("max_evaluations") && stderr(&o).contains("at least 1"));
    assert!(!out.exists());
}

#[test]
fn a_failed_evaluation_is_a_state_with_empty_cells_never_nan() {
    let tmp = tempfile::tempdir().expect("tempdir");
    // A start-up kick far past any physical one: every run diverges at once.
    let crushing = edit(&PROBLEM, "lateral_impulse = 0.1 ", "lateral_impulse = 1e5 ");
    let problem = write_problem(tmp.path(), &crushing);
    let out = tmp.path().join("out");
    let o = run(&problem, &out, &["-q", "--no-sensitivity"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = fs::read_to_string(out.join("evaluations.csv")).expect("csv");
    let mut rows = csv.lines();
    let header: Vec<&str> = rows.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (state, peak, total) = (col("state"), col("peak_spl_db"), col("total_spl_db"));
    let mut failed = 0;
    for row in rows {
        let cells: Vec<&str> = row.split(',').collect();
        if cells[state] != "completed" {
            failed += 1;
            // The state says why: the kick lifts the wheel off the rail or diverges.
            assert!(
                cells[state].contains("loss of contact") || cells[state].contains("diverged"),
                "{row}"
            );
            assert!(cells[peak].is_empty() && cells[total].is_empty(), "{row}");
        }
    }
    assert!(failed > 0, "no evaluation failed: {csv}");
    for name in names(&out) {
        if name.ends_with(".csv") || name.ends_with(".json") {
            let text = fs::read_to_string(out.join(&name)).expect("text");
            let tokens: BTreeSet<String> = text
                .split(|c: char| !c.is_ascii_alphanumeric())
                .map(str::to_ascii_lowercase)
                .collect();
            for bad in ["nan", "inf", "infinity"] {
                assert!(!tokens.contains(bad), "{name} holds {bad}");
            }
        }
    }
    // The sweeps' failed levels are null, and the data read back.
    let data = json(&out.join("report-data.json"));
    assert!(
        data["sweeps"][0]["peak_spl_db"][0].is_null(),
        "{}",
        data["sweeps"]
    );
    let o = dither_opt()
        .arg("report")
        .arg(&out)
        .output()
        .expect("report");
    assert!(o.status.success(), "{}", stderr(&o));
}
