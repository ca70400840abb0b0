//! The search's checkpoint file: written whole or not at all, and verified before use.
//!
//! A checkpoint is a [`crate::sealed`] file (magic [`MAGIC`], length, SHA-256, payload;
//! written to a temporary file and renamed): a run killed while writing leaves the previous
//! checkpoint, never a truncated one. A file that fails a check is refused with
//! [`CheckpointError::Corrupt`], naming the file, and is never resumed from. The payload is
//! CBOR (RFC 8949) because it is self-describing: the evaluation details leave out empty
//! optional fields, which a fixed-layout encoding cannot read back, and keep NaN levels,
//! which JSON cannot hold.

use std::fs;
use std::path::{Path, PathBuf};

use argmin::core::checkpointing::{Checkpoint, CheckpointingFrequency};
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::trust_region::{MultiObjectiveTrustRegion, SearchState};
use crate::sealed::{SealedError, SealedFile};

/// First bytes of every checkpoint file (format 1).
pub const MAGIC: &[u8; 8] = b"DOCKPT01";

/// Extension of checkpoint files.
pub const EXTENSION: &str = "arg";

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

impl From<SealedError> for CheckpointError {
    fn from(e: SealedError) -> Self {
        match e {
            SealedError::Io { path, source } => Self::Io { path, source },
            SealedError::Corrupt { path, reason } => Self::Corrupt { path, reason },
        }
    }
}

/// One checkpoint file of the search.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckpointFile {
    file: SealedFile,
}

impl CheckpointFile {
    /// The checkpoint `name`.arg in `directory`.
    pub fn new(directory: &Path, name: &str) -> Self {
        Self {
            file: SealedFile::new(directory.join(format!("{name}.{EXTENSION}")), *MAGIC),
        }
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        self.file.path()
    }

    /// Writes `payload` with its header: to a temporary file, then renamed over the
    /// checkpoint.
    pub fn write(&self, payload: &[u8]) -> Result<(), CheckpointError> {
        Ok(self.file.write(payload)?)
    }

    /// The verified payload, or `None` when there is no checkpoint.
    pub fn read(&self) -> Result<Option<Vec<u8>>, CheckpointError> {
        Ok(self.file.read()?)
    }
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
            SealedFile::new(path, *MAGIC).verify(bytes)?;
        }
    }
    Ok(())
}

/// Removes the temporary files of checkpoint writes that did not finish in `directory`
/// (an abort exits without waiting for one).
pub fn remove_partials(directory: &Path) {
    crate::sealed::remove_partials(directory)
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
            path: file.path().to_path_buf(),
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
                path: self.file.path().to_path_buf(),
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
        let bytes = fs::read(file.path()).expect("bytes");
        fs::write(file.path(), &bytes[..bytes.len() - 2]).expect("truncate");
        let e = file.read().expect_err("truncated");
        assert!(e.to_string().contains("truncated"), "{e}");
        let mut flipped = bytes.clone();
        flipped[48 + 1] ^= 0x10;
        fs::write(file.path(), &flipped).expect("flip");
        let e = verify_directory(dir.path()).expect_err("altered");
        assert!(e.to_string().contains("c.arg") && e.to_string().contains("SHA-256"));
    }
}
