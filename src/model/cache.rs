//! The model-build cache: a built [`Model`] stored under the content hash of everything its
//! build reads, so that a second command on an unchanged problem skips the wheel's finite
//! elements and boundary elements, the track fit and the actuators' bodies.
//!
//! The key is the SHA-256 of
//! - the tool's version and the running executable's own SHA-256 (a rebuilt binary, whose
//!   physics may differ, never reads an entry another build wrote);
//! - the parsed problem with its defaults (CBOR), not the file's bytes: a comment edit keeps
//!   the entry, any changed value, and a problem changed in memory after parsing, does not;
//! - the path and bytes of every data file the problem references (modal file, receptance
//!   file).
//!
//! An entry is a [`crate::sealed`] file (written to a temporary file and renamed, with its
//! own SHA-256): concurrent runs each rename a whole entry, and one that fails any check
//! (truncated, altered, written by another format, holding another key) is reported and
//! rebuilt over, never used. The payload is the components in CBOR, whose floats read back
//! bit for bit, so a model from the cache gives the same numbers as one just built.
//!
//! The cache writes one file per problem outside any run's output folder; it is the one
//! writer of files below the report layer, because what it writes is a copy of the model,
//! not a result.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use sha2::{Digest, Sha256};

use super::{ActuatorModel, Model, ModelError};
use crate::contact::Contact;
use crate::metrics::MetricsSettings;
use crate::problem::LoadedProblem;
use crate::radiation::{Radiator, WheelFarField};
use crate::sealed::{SealedError, SealedFile};
use crate::sim::SimSettings;
use crate::track::TrackModel;
use crate::wheel::WheelModel;

/// First bytes of a cache entry (format 1).
const MAGIC: [u8; 8] = *b"DOMODEL1";

/// Environment variable naming the cache folder; `off` (or empty) turns the cache off.
pub const CACHE_DIR_VARIABLE: &str = "DITHER_OPT_CACHE_DIR";

/// Entries kept in the folder: older ones (by modification time) are removed after a
/// write, so that a parameter study does not fill the disk (the case study's entry is 49 MB).
pub const KEPT_ENTRIES: usize = 16;

/// Where built models are kept, if anywhere.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BuildCache {
    dir: Option<PathBuf>,
}

/// What the cache did for one build.
#[derive(Debug, Clone, PartialEq)]
pub enum CacheOutcome {
    /// The model was read from the entry.
    Hit(PathBuf),
    /// No entry: the model was built and stored.
    Stored(PathBuf),
    /// The entry failed a check (why): the model was built and stored over it.
    Rebuilt {
        /// The entry.
        path: PathBuf,
        /// Which check failed.
        reason: String,
    },
    /// The model was built but could not be stored (why): the next command builds again.
    NotStored {
        /// The entry.
        path: PathBuf,
        /// What failed.
        reason: String,
    },
    /// The cache is off: the model was built.
    Off,
}

impl CacheOutcome {
    /// One line for a terminal: what the build cost and why, `None` when there is nothing
    /// to say (a plain store).
    pub fn describe(&self) -> Option<String> {
        match self {
            Self::Hit(path) => Some(format!("model read from the cache ({})", path.display())),
            Self::Rebuilt { path, reason } => Some(format!(
                "model cache entry {} was unusable ({reason}): rebuilt",
                path.display()
            )),
            Self::NotStored { path, reason } => Some(format!(
                "model could not be cached at {} ({reason})",
                path.display()
            )),
            Self::Stored(_) | Self::Off => None,
        }
    }
}

impl BuildCache {
    /// No cache: every build is done in full.
    pub fn off() -> Self {
        Self { dir: None }
    }

    /// Entries in `dir` (created when first written).
    pub fn at(dir: impl Into<PathBuf>) -> Self {
        Self {
            dir: Some(dir.into()),
        }
    }

    /// The folder of [`CACHE_DIR_VARIABLE`] if set (`off` or empty: no cache), else
    /// `$XDG_CACHE_HOME/dither-opt`, else `$HOME/.cache/dither-opt`, else no cache.
    pub fn from_environment() -> Self {
        let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
        match std::env::var_os(CACHE_DIR_VARIABLE) {
            Some(v) if v.is_empty() || v == "off" => Self::off(),
            Some(v) => Self::at(v),
            None => var("XDG_CACHE_HOME")
                .map(PathBuf::from)
                .or_else(|| var("HOME").map(|h| PathBuf::from(h).join(".cache")))
                .map_or_else(Self::off, |d| Self::at(d.join("dither-opt"))),
        }
    }

    /// The folder, if the cache is on.
    pub fn dir(&self) -> Option<&Path> {
        self.dir.as_deref()
    }
}

/// The built components, in the order they are stored.
type Components = (
    WheelModel,
    TrackModel,
    Contact,
    Radiator,
    WheelFarField,
    super::listen::Listener,
    Vec<ActuatorModel>,
    SimSettings,
    MetricsSettings,
    f64,
);

impl Model {
    /// [`Model::build`] through `cache`: the stored model when the entry for `loaded` is
    /// whole and holds this key, else a fresh build, stored for the next command. Input
    /// errors are found as a fresh build finds them (a problem that cannot be built never
    /// has an entry).
    pub fn build_cached(
        loaded: &LoadedProblem,
        cache: &BuildCache,
    ) -> Result<(Model, CacheOutcome), ModelError> {
        let Some(dir) = cache.dir() else {
            return Ok((Model::build(loaded)?, CacheOutcome::Off));
        };
        let key = cache_key(loaded)?;
        let file = entry_file(dir, &key);
        let path = file.path().to_path_buf();
        let unusable = match read_entry(&file, &key) {
            Ok(Some(components)) => {
                return Ok((assemble(loaded, components), CacheOutcome::Hit(path)));
            }
            Ok(None) => None,
            Err(reason) => Some(reason),
        };
        let model = Model::build(loaded)?;
        let stored = encode(&model, &key)
            .map_err(|e| e.to_string())
            .and_then(|payload| file.write(&payload).map_err(|e| e.to_string()));
        let outcome = match (stored, unusable) {
            (Err(reason), _) => CacheOutcome::NotStored { path, reason },
            (Ok(()), Some(reason)) => CacheOutcome::Rebuilt { path, reason },
            (Ok(()), None) => {
                prune(dir, KEPT_ENTRIES);
                CacheOutcome::Stored(path)
            }
        };
        Ok((model, outcome))
    }

    /// The model of `loaded` if `cache` holds a whole entry for it; never builds. For the
    /// commands that need one component only (`modes`, `track`): they take it from an
    /// entry where there is one, and build just that component otherwise.
    pub fn cached(loaded: &LoadedProblem, cache: &BuildCache) -> Option<Model> {
        let dir = cache.dir()?;
        let key = cache_key(loaded).ok()?;
        read_entry(&entry_file(dir, &key), &key)
            .ok()
            .flatten()
            .map(|components| assemble(loaded, components))
    }
}

/// The components of a whole entry holding `key`; `None` when there is no entry; why it
/// cannot be used otherwise.
fn read_entry(file: &SealedFile, key: &str) -> Result<Option<Components>, String> {
    match file.read() {
        Ok(Some(payload)) => decode(&payload, key).map(Some),
        Ok(None) => Ok(None),
        Err(SealedError::Corrupt { reason, .. }) => Err(reason),
        Err(SealedError::Io { source, .. }) => Err(source.to_string()),
    }
}

fn entry_file(dir: &Path, key: &str) -> SealedFile {
    SealedFile::new(dir.join(format!("{}.model", &key[..32])), MAGIC)
}

/// The entry's key (module doc), lower-case hex.
pub fn cache_key(loaded: &LoadedProblem) -> Result<String, ModelError> {
    let mut hash = Sha256::new();
    hash.update(b"dither-opt model build\0");
    hash.update(env!("CARGO_PKG_VERSION").as_bytes());
    hash.update(executable_hash());
    let mut problem = Vec::new();
    // Encoding a parsed problem into memory cannot fail; if it ever did, the key would
    // still differ from every stored one (the message is hashed instead).
    if let Err(e) = ciborium::into_writer(&loaded.problem, &mut problem) {
        problem = e.to_string().into_bytes();
    }
    hash.update((problem.len() as u64).to_le_bytes());
    hash.update(&problem);
    let p = &loaded.problem;
    let files = [
        (p.wheel.modal_file.as_ref(), "wheel.modal_file"),
        (p.track.receptance_file.as_ref(), "track.receptance_file"),
    ];
    for (path, field) in files {
        if let Some(path) = path {
            let text = loaded.read_data_file(path, field)?.text;
            hash.update(field.as_bytes());
            hash.update(path.to_string_lossy().as_bytes());
            hash.update((text.len() as u64).to_le_bytes());
            hash.update(text.as_bytes());
        }
    }
    Ok(hex(&hash.finalize()))
}

/// SHA-256 of the running executable, once per process; empty where it cannot be read
/// (then the version alone keys the build).
fn executable_hash() -> &'static [u8] {
    static HASH: OnceLock<Vec<u8>> = OnceLock::new();
    HASH.get_or_init(|| {
        std::env::current_exe()
            .and_then(std::fs::read)
            .map(|bytes| Sha256::digest(bytes).to_vec())
            .unwrap_or_default()
    })
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn encode(model: &Model, key: &str) -> Result<Vec<u8>, ciborium::ser::Error<std::io::Error>> {
    let components = (
        &model.wheel,
        &model.track,
        &model.contact,
        &model.radiator,
        &*model.far_field,
        &model.listener,
        &model.actuators,
        &model.settings,
        &model.metrics,
        model.tracking_factor,
    );
    let mut payload = Vec::new();
    ciborium::into_writer(&(key, components), &mut payload)?;
    Ok(payload)
}

fn decode(payload: &[u8], key: &str) -> Result<Components, String> {
    let (stored, components): (String, Components) = ciborium::from_reader(payload)
        .map_err(|e| format!("the payload does not decode as this model ({e})"))?;
    if stored != key {
        return Err(format!(
            "it holds the model of another problem (key {stored})"
        ));
    }
    Ok(components)
}

fn assemble(loaded: &LoadedProblem, c: Components) -> Model {
    let (wheel, track, contact, radiator, far_field, listener, actuators, settings, metrics, f) = c;
    // The entry is the build of `loaded`; should a data file have become unreadable since,
    // its components are simply not reused.
    let catalogue: Vec<_> = actuators.iter().map(|a| a.actuator.clone()).collect();
    let keys = super::BuildKeys::of(loaded, settings.sample_rate, &catalogue).unwrap_or_default();
    Model {
        loaded: loaded.clone(),
        wheel,
        track,
        contact,
        radiator,
        far_field: std::sync::Arc::new(far_field),
        listener,
        actuators,
        settings,
        metrics,
        tracking_factor: f,
        keys,
    }
}

/// Removes all but the `keep` newest entries of `dir` (a temporary file may be another
/// process's write in progress and is left alone).
fn prune(dir: &Path, keep: usize) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut models: Vec<(std::time::SystemTime, PathBuf)> = entries
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "model"))
        .filter_map(|e| Some((e.metadata().ok()?.modified().ok()?, e.path())))
        .collect();
    if models.len() <= keep {
        return;
    }
    models.sort();
    for (_, path) in &models[..models.len() - keep] {
        let _ = std::fs::remove_file(path);
    }
}
