//! Files written whole or not at all, that carry their own check: the search's checkpoints
//! and the model-build cache.
//!
//! A sealed file is written to a temporary file beside its final name and renamed over it
//! (a rename within one file system is atomic): a process killed while writing leaves the
//! previous file, never a truncated one, and two processes writing the same file at once
//! each rename a whole file of their own (the temporary name carries the process id and a
//! counter). Layout:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | the file kind's magic |
//! | 8 | payload length, little-endian |
//! | 32 | SHA-256 of the payload |
//! | rest | the payload |
//!
//! Reading checks all three; a file that fails any check is [`SealedError::Corrupt`], naming
//! the file and the check.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use sha2::{Digest, Sha256};

/// Marks the temporary file of a write in progress (followed by the writer's id).
pub const TEMPORARY_MARK: &str = ".partial";

const HEADER_LEN: usize = 8 + 8 + 32;

/// Errors of reading or writing a sealed file; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum SealedError {
    /// A file-system operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not a whole file of its kind (truncated, altered, foreign).
    #[error("{path}: {reason}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Which check failed.
        reason: String,
    },
}

/// One sealed file: its path and the magic its kind starts with.
#[derive(Debug, Clone, PartialEq)]
pub struct SealedFile {
    path: PathBuf,
    magic: [u8; 8],
}

impl SealedFile {
    /// The sealed file at `path`, of the kind that starts with `magic`.
    pub fn new(path: PathBuf, magic: [u8; 8]) -> Self {
        Self { path, magic }
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary file this process's next write goes to.
    fn temporary(&self) -> PathBuf {
        static WRITES: AtomicU64 = AtomicU64::new(0);
        let mut name = self.path.clone().into_os_string();
        name.push(format!(
            "{TEMPORARY_MARK}-{}-{}",
            std::process::id(),
            WRITES.fetch_add(1, Ordering::Relaxed)
        ));
        PathBuf::from(name)
    }

    /// Writes `payload` with its header: to a temporary file, flushed, then renamed over
    /// the file. The directory is created if missing.
    pub fn write(&self, payload: &[u8]) -> Result<(), SealedError> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| SealedError::Io { path, source }
        };
        if let Some(dir) = self.path.parent().filter(|d| !d.as_os_str().is_empty()) {
            fs::create_dir_all(dir).map_err(io(dir))?;
        }
        let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len());
        bytes.extend_from_slice(&self.magic);
        bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&Sha256::digest(payload));
        bytes.extend_from_slice(payload);
        let temporary = self.temporary();
        let written = fs::write(&temporary, &bytes)
            .map_err(io(&temporary))
            .and_then(|()| fs::rename(&temporary, &self.path).map_err(io(&self.path)));
        if written.is_err() {
            // The temporary file is this write's own; the target is untouched.
            let _ = fs::remove_file(&temporary);
        }
        written
    }

    /// The verified payload, or `None` when there is no file.
    pub fn read(&self) -> Result<Option<Vec<u8>>, SealedError> {
        let bytes = match fs::read(&self.path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => {
                return Err(SealedError::Io {
                    path: self.path.clone(),
                    source,
                })
            }
        };
        self.verify(bytes).map(Some)
    }

    /// Checks a file's header against its payload; returns the payload.
    pub fn verify(&self, mut bytes: Vec<u8>) -> Result<Vec<u8>, SealedError> {
        let corrupt = |reason: String| SealedError::Corrupt {
            path: self.path.clone(),
            reason,
        };
        if bytes.len() < HEADER_LEN || bytes[..8] != self.magic {
            return Err(corrupt(format!(
                "no header ({} bytes; the file should start with {:?})",
                bytes.len(),
                String::from_utf8_lossy(&self.magic)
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
}

/// Removes the temporary files of writes that did not finish in `directory` (a killed
/// process leaves its own).
pub fn remove_partials(directory: &Path) {
    let Ok(entries) = fs::read_dir(directory) else {
        return;
    };
    for entry in entries.flatten() {
        if entry.file_name().to_string_lossy().contains(TEMPORARY_MARK) {
            let _ = fs::remove_file(entry.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_file_reads_back_and_a_damaged_one_is_refused() {
        let dir = tempfile::tempdir().expect("temp dir");
        let file = SealedFile::new(dir.path().join("f.bin"), *b"TESTMAG1");
        assert_eq!(file.read().expect("none yet"), None);
        file.write(b"payload").expect("write");
        assert_eq!(file.read().expect("read").as_deref(), Some(&b"payload"[..]));
        let left: Vec<_> = fs::read_dir(dir.path()).expect("dir").flatten().collect();
        assert_eq!(left.len(), 1, "no temporary file is left");
        let bytes = fs::read(file.path()).expect("bytes");
        fs::write(file.path(), &bytes[..bytes.len() - 2]).expect("truncate");
        assert!(file
            .read()
            .expect_err("truncated")
            .to_string()
            .contains("truncated"));
        let mut flipped = bytes.clone();
        flipped[HEADER_LEN + 1] ^= 0x10;
        fs::write(file.path(), &flipped).expect("flip");
        assert!(file
            .read()
            .expect_err("altered")
            .to_string()
            .contains("SHA-256"));
        let other = SealedFile::new(file.path().to_path_buf(), *b"OTHERKND");
        fs::write(file.path(), &bytes).expect("restore");
        assert!(other
            .read()
            .expect_err("foreign")
            .to_string()
            .contains("header"));
    }

    #[test]
    fn concurrent_writers_each_rename_a_whole_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let file = SealedFile::new(dir.path().join("f.bin"), *b"TESTMAG1");
        let payload = vec![7u8; 1 << 20];
        std::thread::scope(|s| {
            for _ in 0..4 {
                s.spawn(|| file.write(&payload).expect("write"));
            }
        });
        assert_eq!(file.read().expect("read"), Some(payload));
    }
}
