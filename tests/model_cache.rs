//! The model-build cache (`dither_opt::model::BuildCache`): a model read from the cache gives
//! the same numbers, bit for bit, as one just built; any changed input misses the entry; a
//! damaged entry or one holding another problem is rebuilt over, never used; concurrent
//! builds leave one whole entry. On the cut-down case study of tests/run_reliability.rs.

use std::fs;

use dither_opt::model::{BuildCache, CacheOutcome, DesignPoint, Model};
use dither_opt::problem::{LoadedProblem, SourceText};

use crate::run_reliability::fixture::{edit, PROBLEM};

fn load(text: &str) -> LoadedProblem {
    let base = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems");
    LoadedProblem::from_source(SourceText::new("cut-down.toml", text), base).expect("loads")
}

/// Every figure of one rail-stack evaluation and the wheel's modes, as CBOR bytes (whose
/// floats are exact; JSON would round).
fn figures(model: &Model) -> Vec<u8> {
    let design = DesignPoint {
        actuator: Some(0),
        amplitude: 10.0,
        frequency: 2000.0,
        relative_bandwidth: None,
    };
    let outcome = model.evaluate(&design);
    assert!(outcome.metrics.is_some(), "{}", outcome.state.describe());
    let mut bytes = Vec::new();
    ciborium::into_writer(&(&outcome, &model.wheel.modes), &mut bytes).expect("encodes");
    bytes
}

fn entry(outcome: &CacheOutcome) -> std::path::PathBuf {
    match outcome {
        CacheOutcome::Stored(p) | CacheOutcome::Hit(p) => p.clone(),
        CacheOutcome::Rebuilt { path, .. } | CacheOutcome::NotStored { path, .. } => path.clone(),
        CacheOutcome::Off => panic!("the cache is on"),
    }
}

#[test]
fn a_cached_model_is_the_built_one_and_a_damaged_entry_is_rebuilt() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cache = BuildCache::at(dir.path());
    let loaded = load(&PROBLEM);

    let (built, first) = Model::build_cached(&loaded, &cache).expect("builds");
    assert!(matches!(first, CacheOutcome::Stored(_)), "{first:?}");
    let (read, second) = Model::build_cached(&loaded, &cache).expect("reads");
    assert!(matches!(second, CacheOutcome::Hit(_)), "{second:?}");
    let reference = figures(&built);
    assert_eq!(
        figures(&read),
        reference,
        "the cached model evaluates differently"
    );
    // Field by field (Debug prints every float exactly): a component field the cache
    // leaves out would show here even where this design does not reach it.
    assert!(
        format!("{read:?}") == format!("{built:?}"),
        "the cached model differs from the built one"
    );

    // A flipped byte in the payload: refused by its SHA-256, rebuilt, the same numbers.
    let path = entry(&second);
    let mut bytes = fs::read(&path).expect("entry");
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0x01;
    fs::write(&path, &bytes).expect("damage");
    let (rebuilt, third) = Model::build_cached(&loaded, &cache).expect("rebuilds");
    match &third {
        CacheOutcome::Rebuilt { reason, .. } => assert!(reason.contains("SHA-256"), "{reason}"),
        other => panic!("a damaged entry was not rebuilt: {other:?}"),
    }
    assert_eq!(figures(&rebuilt), reference);

    // Truncated (a disk that filled up): refused, rebuilt.
    let bytes = fs::read(&path).expect("entry");
    fs::write(&path, &bytes[..bytes.len() / 3]).expect("truncate");
    let (_, fourth) = Model::build_cached(&loaded, &cache).expect("rebuilds");
    assert!(matches!(fourth, CacheOutcome::Rebuilt { .. }), "{fourth:?}");
    assert!(matches!(
        Model::build_cached(&loaded, &cache).expect("reads").1,
        CacheOutcome::Hit(_)
    ));
}

#[test]
fn a_changed_input_misses_the_entry_and_a_foreign_entry_is_not_used() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cache = BuildCache::at(dir.path());
    let loaded = load(&PROBLEM);
    let (_, stored) = Model::build_cached(&loaded, &cache).expect("builds");

    // A comment is not an input: the same entry.
    let commented = load(&format!("# a note\n{}", *PROBLEM));
    let (_, same) = Model::build_cached(&commented, &cache).expect("reads");
    assert_eq!(entry(&same), entry(&stored));
    assert!(matches!(same, CacheOutcome::Hit(_)), "{same:?}");

    // One value changed, in the file or in memory after parsing: another entry.
    let damped = load(&edit(&PROBLEM, "speed_kmh = 45.0", "speed_kmh = 46.0"));
    let (_, other) = Model::build_cached(&damped, &cache).expect("builds");
    assert!(matches!(other, CacheOutcome::Stored(_)), "{other:?}");
    assert_ne!(entry(&other), entry(&stored));
    let mut in_memory = loaded.clone();
    in_memory.problem.operating.normal_force *= 1.01;
    let key = dither_opt::model::cache_key(&in_memory).expect("key");
    assert_ne!(key, dither_opt::model::cache_key(&loaded).expect("key"));

    // The other problem's entry put under this one's name: whole, but not this model.
    fs::copy(entry(&other), entry(&stored)).expect("copy");
    let (model, outcome) = Model::build_cached(&loaded, &cache).expect("rebuilds");
    match &outcome {
        CacheOutcome::Rebuilt { reason, .. } => {
            assert!(reason.contains("another problem"), "{reason}")
        }
        other => panic!("a foreign entry was used: {other:?}"),
    }
    assert_eq!(model.loaded.problem.operating.speed_kmh, 45.0);
}

#[test]
fn concurrent_builds_leave_one_whole_entry() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cache = BuildCache::at(dir.path());
    let loaded = load(&PROBLEM);
    let outcomes: Vec<CacheOutcome> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..2)
            .map(|_| s.spawn(|| Model::build_cached(&loaded, &cache).expect("builds").1))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("joins"))
            .collect()
    });
    for o in &outcomes {
        assert!(
            matches!(o, CacheOutcome::Stored(_) | CacheOutcome::Hit(_)),
            "{o:?}"
        );
    }
    let files: Vec<_> = fs::read_dir(dir.path()).expect("dir").flatten().collect();
    assert_eq!(files.len(), 1, "one entry, no temporary file left");
    let (_, last) = Model::build_cached(&loaded, &cache).expect("reads");
    assert!(matches!(last, CacheOutcome::Hit(_)), "{last:?}");
}
