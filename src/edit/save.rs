//! Writing files so that a crash or a full disk never leaves half a file.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Why a save did not happen.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SaveError {
    /// The file changed on disk since it was loaded or last saved.
    #[error("{} changed on disk since it was loaded; overwrite it?", file.display())]
    ChangedOnDisk { file: PathBuf },
    /// There is no file yet (a new or built-in scenario): a path is needed.
    #[error("this scenario has no file yet; save it as a new file")]
    NoPath,
    /// The target exists and is not the file being edited.
    #[error("{} already exists; overwrite it?", file.display())]
    Exists { file: PathBuf },
    /// Writing failed; the original file is untouched and the edits are kept.
    #[error("could not save {}: {reason}; the file on disk is unchanged and your edits are kept", file.display())]
    Io { file: PathBuf, reason: String },
}

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `text` to `file` through a temporary file in the same folder and a rename.
///
/// Either the whole new text is in place afterwards, or the old file is untouched.
///
/// # Errors
/// [`SaveError::Io`] with the reason, after removing the temporary file.
pub fn write_atomically(file: &Path, text: &str) -> Result<(), SaveError> {
    let io = |e: std::io::Error| SaveError::Io {
        file: file.to_path_buf(),
        reason: e.to_string(),
    };
    let dir = match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = file
        .file_name()
        .map_or_else(|| "scenario".into(), |n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(
        ".{name}.tmp-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = (|| {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, file)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}
