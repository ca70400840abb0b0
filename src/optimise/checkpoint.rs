//! The search's checkpoint file: written whole or not at all, and verified before use.
//!
//! A checkpoint is written to a temporary file beside its final name and renamed over it
//! (a rename within one file system is atomic): a run killed while writing leaves the
//! previous checkpoint, never a truncated one. The file carries its own check:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | [`MAGIC`] |
//! | 8 | payload length, little-endian |
//! | 32 | SHA-256 of the payload |
//! | rest | the payload: the solver and its state (CBOR, RFC 8949) |
//!
//! Reading checks all three; a file that fails any check is refused with
//! [`CheckpointError::Corrupt`], naming the file, and is never resumed from. The payload is
//! CBOR because it is self-describing: the evaluation details leave out empty optional
//! fields, which a fixed-layout encoding cannot read back, and keep NaN levels, which JSON
//! cannot hold.

use std::fs;
use std::path::{Path, PathBuf};

use argmin::core::checkpointing::{Checkpoint, CheckpointingFrequency};
use serde::de::DeserializeOwned;
use serde::Serialize;
use sha2::{Digest, Sha256};

use super::trust_region::{MultiObjectiveTrustRegion, SearchState};

/// First bytes of every checkpoint file (format 1).
pub const MAGIC: &[u8; 8] = b"DOCKPT01";

/// Extension of checkpoint files.
pub const EXTENSION: &str = "arg";

/// Suffix of the temporary file a checkpoint is written to before its rename.
const TEMPORARY_SUFFIX: &str = ".partial";

const HEADER_LEN: usize = 8 + 8 + 32;

/// Errors of reading or writing a checkpoint; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// A file-system operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not a whole checkpoint of this format (truncated, altered, foreign).
    #[error("{path}: corrupt checkpoint: {reason}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Which check failed.
        reason: String,
    },
    /// The solver could not be encoded.
    #[error("{path}: cannot encode the checkpoint: {message}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
}

/// One checkpoint file of the search.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckpointFile {
    path: PathBuf,
}

impl CheckpointFile {
    /// The checkpoint `name`.arg in `directory`.
    pub fn new(directory: &Path, name: &str) -> Self {
        Self {
            path: directory.join(format!("{name}.{EXTENSION}")),
        }
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn temporary(&self) -> PathBuf {
        let mut name = self.path.clone().into_os_string();
        name.push(TEMPORARY_SUFFIX);
        PathBuf::from(name)
    }

    /// Writes `payload` with its header: to the temporary file, then renamed over the
    /// checkpoint.
    pub fn write(&self, payload: &[u8]) -> Result<(), CheckpointError> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| CheckpointError::Io { path, source }
        };
        if let Some(dir) = self.path.parent() {
            fs::create_dir_all(dir).map_err(io(dir))?;
        }
        let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len());
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&Sha256::digest(payload));
        bytes.extend_from_slice(payload);
        let temporary = self.temporary();
        fs::write(&temporary, &bytes).map_err(io(&temporary))?;
        fs::rename(&temporary, &self.path).map_err(io(&self.path))
    }

    /// The verified payload, or `None` when there is no checkpoint.
    pub fn read(&self) -> Result<Option<Vec<u8>>, CheckpointError> {
        let bytes = match fs::read(&self.path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => {
                return Err(CheckpointError::Io {
                    path: self.path.clone(),
                    source,
                })
            }
        };
        verify(&self.path, bytes).map(Some)
    }

    /// Removes a temporary file left by a write that did not finish.
    pub fn remove_partial(&self) {
        let _ = fs::remove_file(self.temporary());
    }
}

/// Checks a checkpoint's header against its payload; returns the payload.
fn verify(path: &Path, mut bytes: Vec<u8>) -> Result<Vec<u8>, CheckpointError> {
    let corrupt = |reason: String| CheckpointError::Corrupt {
        path: path.to_path_buf(),
        reason,
    };
    if bytes.len() < HEADER_LEN || &bytes[..8] != MAGIC {
        return Err(corrupt(format!(
            "no checkpoint header ({} bytes; a checkpoint starts with {:?})",
            bytes.len(),
            String::from_utf8_lossy(MAGIC)
        )));
    }
    let mut length = [0u8; 8];
    length.copy_from_slice(&bytes[8..16]);
    let expected = u64::from_le_bytes(length);
    let found = (bytes.len() - HEADER_LEN) as u64;
    if expected != found {
        return Err(corrupt(format!(
            "{found} payload bytes where the header promises {expected} (truncated?)"
        )));
    }
    if Sha256::digest(&bytes[HEADER_LEN..]).as_slice() != &bytes[16..HEADER_LEN] {
        return Err(corrupt(
            "the payload does not match its SHA-256 (the file was altered)".into(),
        ));
    }
    Ok(bytes.split_off(HEADER_LEN))
}

/// Verifies every checkpoint file in `directory` (none, or no directory, is fine): a
/// resumed run refuses a corrupt one before any work.
pub fn verify_directory(directory: &Path) -> Result<(), CheckpointError> {
    let entries = match fs::read_dir(directory) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(source) => {
            return Err(CheckpointError::Io {
                path: directory.to_path_buf(),
                source,
            })
        }
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.extension().and_then(|e| e.to_str()) == Some(EXTENSION) {
            let bytes = fs::read(&path).map_err(|source| CheckpointError::Io {
                path: path.clone(),
                source,
            })?;
            verify(&path, bytes)?;
        }
    }
    Ok(())
}

/// Removes the temporary files of checkpoint writes that did not finish in `directory`
/// (an abort exits without waiting for one).
pub fn remove_partials(directory: &Path) {
    let Ok(entries) = fs::read_dir(directory) else {
        return;
    };
    for entry in entries.flatten() {
        if entry
            .file_name()
            .to_string_lossy()
            .ends_with(TEMPORARY_SUFFIX)
        {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// The solver and its state from a checkpoint file, or `None` when there is none.
pub fn load<D>(
    file: &CheckpointFile,
) -> Result<Option<(MultiObjectiveTrustRegion<D>, SearchState)>, CheckpointError>
where
    D: Clone + Send + Sync + Serialize + DeserializeOwned,
{
    let Some(payload) = file.read()? else {
        return Ok(None);
    };
    ciborium::from_reader(payload.as_slice())
        .map(Some)
        .map_err(|e| CheckpointError::Corrupt {
            path: file.path.clone(),
            reason: format!("the payload does not decode as this search ({e})"),
        })
}

/// The argmin checkpoint of the search: saves after every batch through a
/// [`CheckpointFile`]. Loading is done before the executor starts ([`load`]), so that a
/// corrupt file is a typed error; `load` here finds nothing.
pub(super) struct SearchCheckpoint {
    pub(super) file: CheckpointFile,
}

impl<D> Checkpoint<MultiObjectiveTrustRegion<D>, SearchState> for SearchCheckpoint
where
    D: Clone + Send + Sync + Serialize + DeserializeOwned,
{
    fn save(
        &self,
        solver: &MultiObjectiveTrustRegion<D>,
        state: &SearchState,
    ) -> Result<(), argmin::core::Error> {
        // A batch cut short by an interrupt is not a state to resume from: the checkpoint
        // of the batch before stays, and a resumed run repeats this batch whole.
        if solver.abandoned() {
            return Ok(());
        }
        let mut payload = Vec::new();
        ciborium::into_writer(&(solver, state), &mut payload).map_err(|e| {
            CheckpointError::Encode {
                path: self.file.path.clone(),
                message: e.to_string(),
            }
        })?;
        self.file.write(&payload)?;
        Ok(())
    }

    fn load(
        &self,
    ) -> Result<Option<(MultiObjectiveTrustRegion<D>, SearchState)>, argmin::core::Error> {
        Ok(None)
    }

    fn frequency(&self) -> CheckpointingFrequency {
        CheckpointingFrequency::Always
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_checkpoint_reads_back_and_a_damaged_one_is_refused() {
        let dir = tempfile::tempdir().expect("temp dir");
        let file = CheckpointFile::new(dir.path(), "c");
        assert_eq!(file.read().expect("none yet"), None);
        file.write(b"payload").expect("write");
        assert_eq!(file.read().expect("read").as_deref(), Some(&b"payload"[..]));
        assert!(!file.temporary().exists());
        let bytes = fs::read(file.path()).expect("bytes");
        fs::write(file.path(), &bytes[..bytes.len() - 2]).expect("truncate");
        let e = file.read().expect_err("truncated");
        assert!(e.to_string().contains("truncated"), "{e}");
        let mut flipped = bytes.clone();
        flipped[HEADER_LEN + 1] ^= 0x10;
        fs::write(file.path(), &flipped).expect("flip");
        let e = verify_directory(dir.path()).expect_err("altered");
        assert!(e.to_string().contains("c.arg") && e.to_string().contains("SHA-256"));
    }
}
