//! The cut-down case study, the one complete run and the process helpers of
//! tests/run_reliability.rs.

use std::collections::BTreeSet;
use std::fs;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};
use std::sync::mpsc::{channel, Receiver};
use std::sync::LazyLock;
use std::time::{Duration, Instant};

/// The shipped case study, the base of the cut-down one.
pub const CASE_STUDY: &str = include_str!("../../problems/paper-r220-freight.toml");

/// The exit code of a run cut short by Ctrl-C.
pub const INTERRUPTED: i32 = 130;

/// `text` with the first `from` replaced by `to`; `from` must be there (a changed case
/// study fails here, not with a slow run).
pub fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "the case study no longer holds {from:?}"
    );
    text.replacen(from, to, 1)
}

/// Where the case study's section `title` starts.
fn section_start(text: &str, title: &str) -> usize {
    text.find(&format!(
        "# ---------------------------------------------------------------- {title}"
    ))
    .unwrap_or_else(|| panic!("the case study has no {title} section"))
}

/// The cut-down case study (see tests/run_reliability.rs).
pub static PROBLEM: LazyLock<String> = LazyLock::new(|| {
    let mut t = CASE_STUDY.to_string();
    // The robust recommendation is the file's last section.
    t.truncate(section_start(&t, "robust recommendation"));
    let first = t.find("[[actuators.entry]]").expect("an actuator");
    let second = first
        + 1
        + t[first + 1..]
            .find("[[actuators.entry]]")
            .expect("a second");
    let radiation = section_start(&t, "radiation");
    t.replace_range(second..radiation, "");
    for range in [
        "wheel-patches-tracked = [1.0, 200.0]",
        "wheel-patches-random = [1.0, 200.0]",
        "wheel-patches = [1.0, 200.0]",
    ] {
        t = edit(&t, range, &format!("# {range}"));
    }
    for (from, to) in [
        (
            "duration = 1.5 ",
            "duration = 0.1\nsample_rate_hz = 50e3\nanalysis_window = 0.05\n#",
        ),
        ("max_evaluations = 400 ", "max_evaluations = 6 "),
        ("wheel_radiation = \"bem\"", "wheel_radiation = \"baffled\""),
        ("headline = \"pass-by\"", "headline = \"fixed-receiver\""),
        ("rail_radiation = true ", "rail_radiation = false "),
        ("frequency_points = 400 ", "frequency_points = 40 "),
        ("max_nodal_diameters = 40", "max_nodal_diameters = 6"),
        ("element_size = 0.010 ", "element_size = 0.03 "),
        ("near_bays = 20 ", "near_bays = 10 "),
        ("doublings = 8 ", "doublings = 5 "),
        ("band_hz = [50.0, 20000.0]", "band_hz = [50.0, 5000.0]"),
        (
            "frequency_hz = [1000.0, 20000.0]",
            "frequency_hz = [1000.0, 4000.0]",
        ),
    ] {
        t = edit(&t, from, to);
    }
    t
});

/// Writes `text` as `dir/problem.toml`.
pub fn write_problem(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("problem.toml");
    fs::write(&path, text).expect("problem written");
    path
}

/// The binary under test.
pub fn dither_opt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dither-opt"))
}

/// `run PROBLEM --threads 1 --out OUT EXTRA...`.
pub fn run(problem: &Path, out: &Path, extra: &[&str]) -> Output {
    dither_opt()
        .arg("run")
        .arg(problem)
        .args(["--threads", "1", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("dither-opt runs")
}

/// A finished command's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every name in `dir`, hidden ones included.
pub fn names(dir: &Path) -> BTreeSet<String> {
    fs::read_dir(dir)
        .map(|entries| {
            entries
                .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

/// A JSON file, parsed.
pub fn json(path: &Path) -> serde_json::Value {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// No staging dir, no lock: nothing of a writer is left.
pub fn assert_no_writer_left(dir: &Path) {
    for name in names(dir) {
        assert!(
            !name.starts_with(".staging-") && name != ".lock",
            "{name} left in {}",
            dir.display()
        );
    }
}

/// The phases of a run.json and their states.
pub fn phases(run_json: &serde_json::Value) -> Vec<(String, String)> {
    run_json["phases"]
        .as_array()
        .expect("phases")
        .iter()
        .map(|p| {
            (
                p["phase"].as_str().expect("phase").to_string(),
                p["state"].as_str().expect("state").to_string(),
            )
        })
        .collect()
}

/// A complete run (sweeps, one sensitivity factor, margins) on one thread of a process
/// whose default pool has three, made once.
pub struct FullRun {
    /// The problem file.
    pub problem: PathBuf,
    /// The output dir.
    pub out: PathBuf,
}

pub static FULL_RUN: LazyLock<FullRun> = LazyLock::new(|| {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run-reliability");
    let _ = fs::remove_dir_all(&root);
    fs::create_dir_all(&root).expect("fixture dir");
    let problem = write_problem(&root, &PROBLEM);
    let out = root.join("full");
    let o = dither_opt()
        .env("RAYON_NUM_THREADS", "3")
        .arg("run")
        .arg(&problem)
        .args(["-q", "--threads", "1", "--sensitivity-factors", "mu_static"])
        .arg("--out")
        .arg(&out)
        .output()
        .expect("full run");
    assert!(o.status.success(), "full run: {}", stderr(&o));
    FullRun { problem, out }
});

/// A copy of the complete run's result set in `dest`.
pub fn copy_of_full_run(dest: &Path) {
    fs::create_dir_all(dest).expect("dest");
    for name in names(&FULL_RUN.out) {
        let from = FULL_RUN.out.join(&name);
        if from.is_file() {
            fs::copy(&from, dest.join(&name)).expect("copy");
        }
    }
}

/// The stderr lines of a child, as they come.
pub fn stderr_lines(child: &mut Child) -> Receiver<String> {
    let (tx, rx) = channel();
    let pipe = child.stderr.take().expect("piped stderr");
    std::thread::spawn(move || {
        for line in BufReader::new(pipe).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Waits for a stderr line containing `needle`; returns the lines read.
pub fn wait_for(lines: &Receiver<String>, needle: &str) -> Vec<String> {
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut seen = Vec::new();
    while Instant::now() < deadline {
        match lines.recv_timeout(Duration::from_millis(100)) {
            Ok(line) => {
                let found = line.contains(needle);
                seen.push(line);
                if found {
                    return seen;
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(_) => break,
        }
    }
    panic!("no stderr line with {needle:?}: {seen:?}");
}

/// Sends SIGINT to a child (`kill -INT`).
pub fn sigint(child: &Child) {
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success(), "kill -INT {}", child.id());
}

/// The exit code of a child, which must end within a minute.
pub fn exit_code(child: &mut Child) -> i32 {
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            return status.code().expect("an exit code, not a signal");
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("the run did not end");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A pid that no process has: a child that ran and was reaped.
pub fn dead_pid() -> u32 {
    let mut child = Command::new("true").spawn().expect("true");
    child.wait().expect("wait");
    child.id()
}
