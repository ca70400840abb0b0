//! One result file written outside a run's output dir (`modes --csv`, `track --csv`,
//! `contact --curve`): through a temporary file beside the target and a rename, so that a
//! reader never sees half a file and a failed write leaves the old file as it was.

use std::fs;
use std::io::Write;
use std::path::Path;

use super::ReportError;

/// Writes `bytes` to `path` atomically (temporary file in the same directory, flushed to
/// disk, then renamed over the target).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| {
            ReportError::io(
                path,
                std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
            )
        })?;
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let written = fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .and_then(|()| fs::rename(&tmp, path));
    written.map_err(|e| {
        // The temporary file is ours; the target is untouched.
        let _ = fs::remove_file(&tmp);
        ReportError::io(path, e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_files_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("curve.csv");
        write_atomically(&path, b"a\n").expect("first");
        write_atomically(&path, b"b\n").expect("second");
        assert_eq!(fs::read(&path).expect("read"), b"b\n");
        assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 1);
        // Into a path under a file: an error naming the path, nothing left behind.
        let err = write_atomically(&path.join("x.csv"), b"c").unwrap_err();
        assert!(err.to_string().contains("curve.csv"), "{err}");
        assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 1);
    }
}
