//! `dither-opt study`: four variants of a cut-down case study (two inline rows, two rows
//! of a CSV table) run on this machine and on the single-node Slurm cluster of
//! `.ci/slurm-up`, merged, and compared; a finished variant is not run again, and a Ctrl-C
//! keeps the finished ones; bad study files are refused with the row and the key, before
//! anything is written.
//!
//! Each run is the cut-down case study of tests/run_reliability.rs without sweeps and
//! sensitivity, 0.3 s long and kicked hard enough (3 N s) that the (2,0) squeal is well
//! above the kick's ring-down within it, judged without the dither's own tone: the front
//! then holds designs quieter than no control, so that the merged table has figures to
//! compare (about 1.5 s a variant on one thread).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::LazyLock;
use std::time::{Duration, Instant, SystemTime};

use dither_opt::problem::study::Study;
use dither_opt::problem::{sha256_hex, LoadedProblem};

use super::run_reliability::fixture::{dither_opt, edit, exit_code, json, sigint, stderr};
use super::run_reliability::fixture::{INTERRUPTED, PROBLEM};

/// The variants in study order and the speed (km/h) each runs at.
const VARIANTS: [(&str, f64); 4] = [
    ("nominal", 45.0),
    ("robust", 45.0),
    ("slow", 30.0),
    ("hard", 45.0),
];

const STUDY: &str = r#"name = "test-network"
base = "base.toml"
table = "rows.csv"

[run]
sweeps = false
sensitivity = false

[[variant]]
name = "nominal"

# Judged over two conditions: the merged table's robustness.
[[variant]]
name = "robust"
set = { "robust.statistic" = "worst", "robust.include_nominal" = true, "robust.uncertain.scenarios" = 1, "robust.uncertain.shear_strength_factor" = [1.0, 1.1] }
"#;

const ROWS: &str = "name,operating.speed_kmh,contact.friction.rail_shear_strength\n\
                    slow,30,\n\
                    hard,,600e6\n";

/// The study's base problem: the cut-down case study, squealing within its 0.3 s.
static BASE: LazyLock<String> = LazyLock::new(|| {
    let mut t = PROBLEM.clone();
    for (from, to) in [
        ("duration = 0.1\n", "duration = 0.3\n"),
        ("analysis_window = 0.05\n", "analysis_window = 0.1\n"),
        ("lateral_impulse = 0.1 ", "lateral_impulse = 3.0 "),
        ("dither_tone = \"counted\"", "dither_tone = \"excluded\""),
    ] {
        t = edit(&t, from, to);
    }
    t
});

/// The study's files, written once.
static STUDY_DIR: LazyLock<PathBuf> = LazyLock::new(|| {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("study");
    let _ = fs::remove_dir_all(&root);
    fs::create_dir_all(&root).expect("study dir");
    fs::write(root.join("base.toml"), BASE.as_str()).expect("base");
    fs::write(root.join("study.toml"), STUDY).expect("study");
    fs::write(root.join("rows.csv"), ROWS).expect("rows");
    root
});

/// `dither-opt -q study ARGS...` in the study's folder.
fn study(args: &[&str]) -> Output {
    dither_opt()
        .current_dir(&*STUDY_DIR)
        .arg("-q")
        .arg("study")
        .args(args)
        .output()
        .expect("dither-opt runs")
}

/// The local study, run once: its output dir.
static LOCAL: LazyLock<PathBuf> = LazyLock::new(|| {
    let o = study(&["study.toml", "--out", "local", "--jobs", "2"]);
    assert!(o.status.success(), "local study: {}", stderr(&o));
    STUDY_DIR.join("local")
});

/// A CSV file as rows of named cells.
fn csv_rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

/// Every file of a variant's result folder with its bytes and modification time.
fn snapshot(dir: &Path) -> BTreeMap<String, (Vec<u8>, SystemTime)> {
    fs::read_dir(dir)
        .expect("result folder")
        .map(|e| {
            let e = e.expect("entry");
            let meta = e.metadata().expect("metadata");
            (
                e.file_name().to_string_lossy().into_owned(),
                (
                    fs::read(e.path()).unwrap_or_default(),
                    meta.modified().expect("mtime"),
                ),
            )
        })
        .collect()
}

#[test]
fn a_local_study_runs_every_variant_and_merges_their_results() {
    let dir = &*LOCAL;
    let record = json(&dir.join("variants.json"));
    let rows = csv_rows(&dir.join("study.csv"));
    assert_eq!(
        rows.len(),
        VARIANTS.len(),
        "one actuator, one row per variant"
    );
    for (i, (name, speed)) in VARIANTS.iter().enumerate() {
        // The variant's file is the base with its row's values, and its run ran that file.
        let problem = dir.join("problems").join(format!("{name}.toml"));
        let text = fs::read_to_string(&problem).expect("variant problem");
        let loaded = LoadedProblem::load(Some(&problem)).expect("the variant loads");
        assert_eq!(loaded.problem.operating.speed_kmh, *speed, "{name}");
        let hash = sha256_hex(text.as_bytes());
        assert_eq!(record["variants"][i]["problem_sha256"], hash.as_str());
        let run = json(&dir.join(name).join("run.json"));
        assert_eq!(run["problem_sha256"], hash.as_str(), "{name}");
        // The table's figures are the variant's own.
        let row = &rows[i];
        assert_eq!(row["variant"], *name);
        assert_eq!(row["problem_sha256"], hash);
        // No control as the front is judged against it: over the conditions where robust.
        let data = json(&dir.join(name).join("report-data.json"));
        let baseline = match &data["robust_baseline"] {
            serde_json::Value::Null => &data["baseline"],
            robust => robust,
        };
        assert_eq!(
            *name == "robust",
            baseline == &data["robust_baseline"],
            "{name}"
        );
        let peak = baseline["peak_spl_db"].as_f64().expect("baseline");
        let total = baseline["total_spl_db"].as_f64().expect("baseline");
        assert_eq!(
            row["baseline_peak_db"].parse::<f64>().ok(),
            Some(peak),
            "{name}"
        );
        assert_eq!(
            row["baseline_total_db"].parse::<f64>().ok(),
            Some(total),
            "{name}"
        );
        // The recommendation: the front's quietest design where it is quieter than no
        // control, read here from the run's own front.
        let front = json(&dir.join(name).join("pareto.json"));
        let quietest = front["front"]
            .as_array()
            .expect("front")
            .iter()
            .map(|entry| &entry[1])
            .filter(|e| e["objectives"][0].is_f64())
            .min_by(|a, b| {
                let peak = |e: &serde_json::Value| e["objectives"][0].as_f64().unwrap_or(0.0);
                peak(a).total_cmp(&peak(b))
            });
        let figure = |key: &str| row[key].parse::<f64>().ok();
        match quietest.filter(|e| e["objectives"][0].as_f64() < Some(peak)) {
            Some(e) => {
                assert_eq!(row["recommendation"], "design", "{name}");
                assert_eq!(figure("peak_db"), e["objectives"][0].as_f64(), "{name}");
                assert_eq!(figure("total_db"), e["objectives"][1].as_f64(), "{name}");
                let design = &e["details"]["design"];
                assert_eq!(
                    figure("amplitude_v"),
                    design["amplitude"].as_f64(),
                    "{name}"
                );
                assert_eq!(
                    figure("frequency_hz"),
                    design["frequency"].as_f64(),
                    "{name}"
                );
                let effort = e["details"]["limits"]["reactive_power"].as_f64();
                assert_eq!(figure("effort_va"), effort, "{name}");
                let reduction = peak - e["objectives"][0].as_f64().unwrap_or(peak);
                assert_eq!(figure("reduction_db"), Some(reduction), "{name}");
                // The robustness: in how many of the conditions the design quenches.
                let conditions = e["details"]["robust"]["conditions"].as_array();
                let count = |key: &str| row[key].parse::<usize>().ok();
                assert_eq!(count("conditions"), conditions.map(Vec::len), "{name}");
                let quenched = conditions.map(|c| {
                    c.iter()
                        .filter(|c| c["squeals"] == serde_json::Value::Bool(false))
                        .count()
                });
                assert_eq!(count("quenched"), quenched, "{name}");
                assert_eq!(*name == "robust", quenched.is_some(), "{name}");
            }
            None => {
                assert_eq!(row["recommendation"], "no control", "{name}");
                assert_eq!(row["reduction_db"], "0", "{name}");
            }
        }
    }
    // The comparisons with the Slurm study and after a Ctrl-C need designs to compare.
    assert!(
        rows.iter().any(|r| r["recommendation"] == "design"),
        "no variant has a design quieter than no control: {rows:?}"
    );
    // Each row's changes move no control's levels: the rows are not one variant four times.
    // The robust row's no control is the worst case over its two conditions, of which the
    // nominal is one: at least the nominal row's, equal when the scenario is the quieter.
    let single: BTreeSet<&String> = rows
        .iter()
        .filter(|r| r["variant"] != "robust")
        .map(|r| &r["baseline_peak_db"])
        .collect();
    assert_eq!(single.len(), rows.len() - 1, "{rows:?}");
    let level = |r: &BTreeMap<String, String>| {
        r["baseline_peak_db"]
            .parse::<f64>()
            .expect("no control's level")
    };
    assert!(level(&rows[1]) >= level(&rows[0]), "{rows:?}");
    assert_eq!(
        rows[1]["conditions"], "2",
        "the robust variant's design: {rows:?}"
    );
    let html = fs::read_to_string(dir.join("study.html")).expect("study.html");
    assert!(
        html.contains("every variant finished"),
        "no variant listed as missing"
    );
    assert!(!html.contains("src=\""), "self-contained");
    assert!(html.contains("<svg"), "the plot of the recommended designs");
}

/// A copy of the local study's result folders (their files) in `dest`, study files aside.
fn copy_of_local_results(dest: &Path) {
    let local = &*LOCAL;
    for (name, _) in VARIANTS {
        fs::create_dir_all(dest.join(name)).expect("dest");
        for entry in fs::read_dir(local.join(name)).expect("result folder") {
            let path = entry.expect("entry").path();
            if path.is_file() {
                let to = dest.join(name).join(path.file_name().expect("a name"));
                fs::copy(&path, to).expect("copy");
            }
        }
    }
}

#[test]
fn a_finished_variant_is_not_run_again() {
    let dir = STUDY_DIR.join("again");
    copy_of_local_results(&dir);
    let before: Vec<_> = VARIANTS
        .iter()
        .map(|(name, _)| snapshot(&dir.join(name)))
        .collect();
    let o = study(&["study.toml", "--out", "again", "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Not a byte, not a modification time: no variant ran.
    for ((name, _), before) in VARIANTS.iter().zip(&before) {
        assert_eq!(&snapshot(&dir.join(name)), before, "{name} changed");
    }
    // The same results merge into the same files.
    let local = &*LOCAL;
    assert_same_merge(&dir, local);
    // A variant whose problem changed is run again: its run is of another problem.
    let record = json(&dir.join("variants.json"));
    let hash = record["variants"][3]["problem_sha256"]
        .as_str()
        .expect("hash");
    let run_json = dir.join("hard/run.json");
    let text = fs::read_to_string(&run_json).expect("run.json");
    fs::write(&run_json, text.replace(hash, &"0".repeat(64))).expect("edited");
    let listing = status("again");
    assert!(
        listing.contains("hard\tunfinished: its run.json is of another problem"),
        "{listing}"
    );
}

/// `study status DIR`'s listing.
fn status(dir: &str) -> String {
    let o = study(&["status", dir]);
    assert!(o.status.success(), "status: {}", stderr(&o));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn a_ctrl_c_keeps_the_finished_variants_and_the_next_call_runs_the_others() {
    let local = &*LOCAL;
    let dir = STUDY_DIR.join("interrupted");
    let mut child = dither_opt()
        .current_dir(&*STUDY_DIR)
        .args([
            "-q",
            "study",
            "study.toml",
            "--out",
            "interrupted",
            "--jobs",
            "1",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("dither-opt starts");
    // One variant at a time: when the first is written, the second is under way.
    let first = dir.join("nominal").join("run.json");
    let deadline = Instant::now() + Duration::from_secs(60);
    while !first.exists() {
        assert!(Instant::now() < deadline, "no variant finished in a minute");
        std::thread::sleep(Duration::from_millis(20));
    }
    sigint(&child);
    assert_eq!(exit_code(&mut child), INTERRUPTED);
    let listing = status("interrupted");
    assert!(listing.contains("nominal\tfinished"), "{listing}");
    assert!(listing.contains("hard\tnot run"), "{listing}");
    let kept = snapshot(&dir.join("nominal"));
    // The next call runs the others only, and the figures are those of an uninterrupted
    // study.
    let o = study(&["study.toml", "--out", "interrupted", "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        snapshot(&dir.join("nominal")),
        kept,
        "nominal was run again"
    );
    assert!(status("interrupted").contains("4 of 4 variants"));
    assert_eq!(
        fs::read(dir.join("study.csv")).expect("csv"),
        fs::read(local.join("study.csv")).expect("csv")
    );
}

/// Why the Slurm cluster cannot take the test's job, if it cannot: no `sinfo`, no
/// controller answering, or no node that serves.
fn slurm_unavailable() -> Option<String> {
    let o = match Command::new("sinfo")
        .args(["-h", "-N", "-o", "%T"])
        .output()
    {
        Ok(o) => o,
        Err(e) => return Some(format!("no `sinfo` ({e})")),
    };
    if !o.status.success() {
        return Some(format!("`sinfo` failed: {}", stderr(&o).trim()));
    }
    let states = String::from_utf8_lossy(&o.stdout).into_owned();
    // `idle*` is a node not responding, `idle+drain` one that takes no job.
    let serving = states
        .lines()
        .any(|s| ["idle", "mixed", "allocated", "completing"].contains(&s.trim()));
    if serving {
        None
    } else {
        Some(format!(
            "no node idle (node states: {})",
            states.split_whitespace().collect::<Vec<_>>().join(", ")
        ))
    }
}

/// Whether the Slurm test can run. When it cannot, it says why on the terminal, past the
/// test harness's capture of `println!`, so that a skip is seen as one; with
/// `DITHER_OPT_REQUIRE_SLURM=1` it fails instead.
fn slurm_up() -> bool {
    let Some(why) = slurm_unavailable() else {
        return true;
    };
    assert!(
        std::env::var("DITHER_OPT_REQUIRE_SLURM").as_deref() != Ok("1"),
        "no Slurm cluster ({why}), and DITHER_OPT_REQUIRE_SLURM=1: run .ci/slurm-up as root"
    );
    let _ = writeln!(
        std::io::stderr().lock(),
        "SKIPPED study::a_study_on_slurm_gives_the_figures_of_the_local_one: no Slurm \
         cluster: {why} (run .ci/slurm-up as root)"
    );
    false
}

/// Waits until Slurm no longer holds job `job` (3 minutes at most); returns the task
/// states seen on the way (`0 RUNNING`).
fn wait_for_job(job: &str) -> BTreeSet<String> {
    let deadline = Instant::now() + Duration::from_secs(180);
    let mut seen = BTreeSet::new();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-r", "-j", job, "-o", "%K %T"])
            .output()
            .expect("squeue");
        let text = String::from_utf8_lossy(&q.stdout).into_owned();
        if text.trim().is_empty() {
            return seen;
        }
        seen.extend(text.lines().map(|l| l.trim().to_string()));
        assert!(
            Instant::now() < deadline,
            "job {job} still queued after 3 minutes: {text}"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The merged files of two study dirs are the same bytes: the summary holds no path and
/// no date, so that identical figures give identical files.
fn assert_same_merge(a: &Path, b: &Path) {
    for file in ["study.csv", "study.json", "study.html"] {
        let read = |d: &Path| fs::read(d.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(read(a) == read(b), "{file} differs");
    }
}

#[test]
fn a_study_on_slurm_gives_the_figures_of_the_local_one() {
    if !slurm_up() {
        return;
    }
    let dir = STUDY_DIR.join("slurm");
    let o = study(&[
        "study.toml",
        "--out",
        "slurm",
        "--slurm",
        "--max-concurrent",
        "2",
    ]);
    assert!(o.status.success(), "submission: {}", stderr(&o));
    let job = String::from_utf8_lossy(&o.stdout).trim().to_string();
    assert!(job.parse::<u64>().is_ok(), "a job id, found {job:?}");
    let script = fs::read_to_string(dir.join("slurm/study.sbatch")).expect("script");
    assert!(script.contains("#SBATCH --array=0-3%2"), "{script}");
    let seen = wait_for_job(&job);
    println!("job {job}: task states seen {seen:?}");
    let listing = status("slurm");
    assert!(listing.contains("4 of 4 variants"), "{listing}");
    let o = study(&["merge", "slurm"]);
    assert!(o.status.success(), "merge: {}", stderr(&o));
    let local = &*LOCAL;
    assert_same_merge(&dir, local);
    // Again: nothing to submit.
    let o = study(&["study.toml", "--out", "slurm", "--slurm"]);
    assert!(o.status.success() && o.stdout.is_empty(), "{}", stderr(&o));
    // A variant whose result is lost is listed as failed and resubmitted alone, with the
    // concurrency limit of the job before.
    fs::remove_file(dir.join("slow/run.json")).expect("remove");
    let listing = status("slurm");
    assert!(listing.contains("slow\tfailed: not run"), "{listing}");
    assert!(listing.contains("3 of 4 variants"), "{listing}");
    let o = study(&["status", "slurm", "--resubmit-failed", "--dry-run"]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(out.contains("--array=2%2 "), "{out}");
    let o = study(&["status", "slurm", "--resubmit-failed"]);
    assert!(o.status.success(), "resubmission: {}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let again = out.lines().last().unwrap_or_default().trim().to_string();
    assert!(
        again.parse::<u64>().is_ok() && again != job,
        "a new job id, found {out:?}"
    );
    wait_for_job(&again);
    let o = study(&["merge", "slurm"]);
    assert!(o.status.success(), "merge: {}", stderr(&o));
    assert_same_merge(&dir, local);
    let jobs = json(&dir.join("slurm/jobs.json"));
    assert_eq!(jobs["jobs"][1]["array"], "2%2", "{jobs}");
}

/// A study file in a fresh folder with the base problem: `study` on it must fail with exit
/// code 2 and write nothing; returns its message.
fn refused(study_text: &str, rows: Option<&str>) -> String {
    let tmp = tempfile::tempdir().expect("tempdir");
    fs::write(tmp.path().join("base.toml"), BASE.as_str()).expect("base");
    fs::write(tmp.path().join("study.toml"), study_text).expect("study");
    if let Some(rows) = rows {
        fs::write(tmp.path().join("rows.csv"), rows).expect("rows");
    }
    let o = dither_opt()
        .current_dir(tmp.path())
        .args(["study", "study.toml", "--out", "out", "--slurm"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!tmp.path().join("out").exists(), "something was written");
    assert!(o.stdout.is_empty(), "something was submitted");
    stderr(&o)
}

#[test]
fn a_bad_study_file_is_refused_at_its_row_and_key() {
    let e = refused("base = \"base.toml\"\njobs = 3\n", None);
    assert!(
        e.contains("study.toml:2:1: jobs: unknown field `jobs`"),
        "{e}"
    );
    let e = refused("base = \"nope.toml\"\n[[variant]]\nname = \"a\"\n", None);
    assert!(
        e.contains("study.toml:1:8: base: expected a readable problem file"),
        "{e}"
    );
    let row = "base = \"base.toml\"\n[[variant]]\nname = \"a\"\n[[variant]]\nname = \"b\"\n";
    let e = refused(
        &format!("{row}set = {{ \"operating.speed_kph\" = 60.0 }}\n"),
        None,
    );
    assert!(
        e.contains("study.toml:6:9: variant `b`: operating.speed_kph: unknown field `speed_kph`"),
        "{e}"
    );
    assert!(e.contains("did you mean `speed_kmh`"), "{e}");
    let e = refused(
        &format!("{row}set = {{ \"operating.speed_kmh\" = 1e6 }}\n"),
        None,
    );
    assert!(
        e.contains("study.toml:6:9: variant `b`: operating.speed_kmh: expected"),
        "{e}"
    );
    assert!(e.contains("km/h"), "{e}");
    let e = refused(&format!("{row}[[variant]]\nname = \"a\"\n"), None);
    assert!(
        e.contains("study.toml:7:8: variant `a`: name: expected a name no other variant has"),
        "{e}"
    );
    assert!(e.contains("first at study.toml:3:8"), "{e}");
    let e = refused(
        "base = \"base.toml\"\ntable = \"rows.csv\"\n",
        Some("name,operating.speed_kmh\nok,50\nx,fast\n"),
    );
    assert!(
        e.contains("rows.csv:3:3: variant `x`: operating.speed_kmh: expected a number in km/h, found \"fast\""),
        "{e}"
    );
}

#[test]
fn the_shipped_example_study_loads_and_its_slurm_dry_run_writes_the_array() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/study-network-example.toml");
    let study = Study::load(&path).expect("the example loads");
    assert!(study.variants.len() >= 5, "a few radii, speeds, frictions");
    let r150 = study.variant("r150-45kmh").expect("r150");
    assert!(r150.text.contains("radius = 150"), "{}", r150.text);
    assert!(
        r150.text.contains("study variant `r150-45kmh`"),
        "its description"
    );
    // No Slurm needed: the files and the command.
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("example");
    let o = dither_opt()
        .arg("study")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .args([
            "--slurm",
            "--dry-run",
            "--partition",
            "debug",
            "--time",
            "1-00:00:00",
        ])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", stderr(&o));
    let n = study.variants.len();
    let command = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        command.starts_with(&format!("sbatch --parsable --array=0-{}%16 ", n - 1)),
        "{command}"
    );
    let script = fs::read_to_string(out.join("slurm/study.sbatch")).expect("script");
    for line in ["#SBATCH --partition=debug", "#SBATCH --time=1-00:00:00"] {
        assert!(script.contains(line), "{script}");
    }
    let names = fs::read_to_string(out.join("slurm/variants.txt")).expect("list");
    assert_eq!(names.lines().count(), n);
    for v in &study.variants {
        let file = fs::read_to_string(out.join("problems").join(format!("{}.toml", v.name)))
            .expect("variant file");
        assert_eq!(sha256_hex(file.as_bytes()), v.hash, "{}", v.name);
    }
    // A time Slurm does not read is refused before anything is written.
    let o = dither_opt()
        .arg("study")
        .arg(&path)
        .arg("--out")
        .arg(tmp.path().join("refused"))
        .args(["--slurm", "--dry-run", "--time", "2 hours"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--time"), "{}", stderr(&o));
    assert!(!tmp.path().join("refused").exists());
}
