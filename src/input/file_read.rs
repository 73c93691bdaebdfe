//! Reading input files: only regular files, at most [`MAX_FILE_BYTES`], never blocking on a
//! FIFO, and every failure an [`InputError::Unreadable`] naming the file.

use std::path::Path;

use crate::input::error::InputError;
use crate::input::limits::MAX_FILE_BYTES;
use crate::input::toml_span::Location;

/// What is wrong with `file` as something to read, if anything: missing, a broken symbolic
/// link, a directory, a FIFO, a device or a socket (only regular files are read, after
/// following symbolic links), or larger than [`MAX_FILE_BYTES`]. Never opens the file, so a
/// FIFO cannot block.
#[must_use]
pub fn file_problem(file: &Path) -> Option<String> {
    match std::fs::metadata(file) {
        Ok(meta) => kind_problem(&meta).or_else(|| size_problem(meta.len())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(file).is_ok() {
                Some("is a symbolic link to a file that does not exist".into())
            } else {
                Some("does not exist".into())
            }
        }
        Err(e) => Some(e.to_string()),
    }
}

/// Why a file of this type is not read, or None for a regular file.
fn kind_problem(meta: &std::fs::Metadata) -> Option<String> {
    let kind = meta.file_type();
    if kind.is_file() {
        return None;
    }
    if kind.is_dir() {
        return Some("is a directory, not a file".into());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        let what = if kind.is_fifo() {
            "a FIFO (named pipe)"
        } else if kind.is_char_device() {
            "a character device"
        } else if kind.is_block_device() {
            "a block device"
        } else if kind.is_socket() {
            "a socket"
        } else {
            "not a regular file"
        };
        if what != "not a regular file" {
            return Some(format!("is {what}, not a regular file"));
        }
    }
    Some("is not a regular file".into())
}

fn size_problem(len: u64) -> Option<String> {
    (len > MAX_FILE_BYTES).then(|| {
        format!(
            "is {len} bytes; files larger than {} MiB are not read",
            MAX_FILE_BYTES / (1024 * 1024)
        )
    })
}

/// Reads a whole text file, mapping failure to [`InputError::Unreadable`].
///
/// Only a regular file is read (after following symbolic links), and at most
/// [`MAX_FILE_BYTES`] of it: a FIFO, a directory or a device is refused before it is opened,
/// the file is opened without blocking and checked again once open (in case it was swapped), and
/// reading stops past the limit.
///
/// # Errors
/// When the file is missing, not a regular file, too large, unreadable or not UTF-8.
pub fn read_text(file: &Path) -> Result<String, InputError> {
    let fail = |reason: String| InputError::Unreadable {
        file: file.to_path_buf(),
        reason,
    };
    let bytes = read_bytes(file)?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let before = String::from_utf8_lossy(bytes.get(..at).unwrap_or_default());
        let l = Location::of_offset(&before, before.len());
        fail(format!(
            "not UTF-8 text: byte 0x{:02x} at line {}, column {} is not valid UTF-8",
            bytes.get(at).copied().unwrap_or(0),
            l.line,
            l.column
        ))
    })
}

/// Reads a whole file's bytes (a mesh), with the checks of [`read_text`].
///
/// # Errors
/// When the file is missing, not a regular file, too large or unreadable.
pub fn read_bytes(file: &Path) -> Result<Vec<u8>, InputError> {
    let fail = |reason: String| InputError::Unreadable {
        file: file.to_path_buf(),
        reason,
    };
    match std::fs::metadata(file) {
        Ok(meta) => {
            if let Some(problem) = kind_problem(&meta).or_else(|| size_problem(meta.len())) {
                return Err(fail(problem));
            }
        }
        Err(e) => {
            let dangling =
                e.kind() == std::io::ErrorKind::NotFound && std::fs::symlink_metadata(file).is_ok();
            return Err(fail(if dangling {
                "is a symbolic link to a file that does not exist".into()
            } else {
                e.to_string()
            }));
        }
    }
    let bytes = read_limited(file).map_err(|e| fail(e.to_string()))?;
    let bytes = match bytes {
        Ok(bytes) => bytes,
        Err(problem) => return Err(fail(problem)),
    };
    Ok(bytes)
}

/// Opens without blocking (a FIFO swapped in after the check cannot hang), re-checks the type
/// of what was opened, and reads at most [`MAX_FILE_BYTES`].
fn read_limited(file: &Path) -> std::io::Result<Result<Vec<u8>, String>> {
    use std::io::Read as _;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt as _;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let f = options.open(file)?;
    let meta = f.metadata()?;
    if let Some(problem) = kind_problem(&meta).or_else(|| size_problem(meta.len())) {
        return Ok(Err(problem));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    f.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if u64::try_from(bytes.len()).unwrap_or(u64::MAX) > MAX_FILE_BYTES {
        return Ok(Err(format!(
            "grew past {} MiB while it was read; files larger than that are not read",
            MAX_FILE_BYTES / (1024 * 1024)
        )));
    }
    Ok(Ok(bytes))
}
