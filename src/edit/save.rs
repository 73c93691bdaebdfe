//! Writing files so that a crash, a full disk or a second writer never loses anything.
//!
//! - The real file is written: a symbolic link is followed ([`real_path`]) and stays a link.
//! - A temporary file in the same folder is renamed over the original, with the original's
//!   mode, owner and group. Where that cannot keep the file what it was (it has other hard
//!   links, or its owner or group cannot be given to a new file), the file is rewritten in
//!   place instead, after a full backup that is removed once the new text is safely written.
//! - [`SaveLock`] holds an advisory lock on the file's folder from the check for changes on
//!   disk to the rename, so two instances saving at once cannot both pass the check.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use crate::input::error::show_path;

/// Why a save did not happen. In every case the file on disk is as it was and the edits are
/// kept.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SaveError {
    /// The file changed on disk since it was loaded or last saved.
    #[error(
        "{} changed on disk since it was loaded; overwrite it?",
        show_path(file)
    )]
    ChangedOnDisk { file: PathBuf },
    /// The file was deleted (or moved away) since it was loaded or last saved.
    #[error(
        "{} was deleted since it was loaded; save it again to recreate it?",
        show_path(file)
    )]
    Deleted { file: PathBuf },
    /// The file is read-only (no write permission for anyone); `changed`: it also changed on
    /// disk since it was loaded.
    #[error(
        "{} is read-only{}; overwrite it anyway?",
        show_path(file),
        if *changed { " and changed on disk since it was loaded" } else { "" }
    )]
    ReadOnly { file: PathBuf, changed: bool },
    /// There is no file yet (a new or built-in scenario): a path is needed.
    #[error("this scenario has no file yet; save it as a new file")]
    NoPath,
    /// The target exists and is not the file being edited.
    #[error("{} already exists; overwrite it?", show_path(file))]
    Exists { file: PathBuf },
    /// Writing failed; the original file is untouched and the edits are kept.
    #[error(
        "could not save {}: {reason}; the file on disk is unchanged and your edits are kept",
        show_path(file)
    )]
    Io { file: PathBuf, reason: String },
}

impl SaveError {
    /// The reason alone, without the file or what happens next (for `workcell new`, which has
    /// no edits to keep).
    #[must_use]
    pub fn reason(&self) -> String {
        match self {
            Self::Io { reason, .. } => reason.clone(),
            Self::ChangedOnDisk { .. } => "it changed on disk".into(),
            Self::Deleted { .. } => "it was deleted".into(),
            Self::ReadOnly { .. } => "it is read-only".into(),
            Self::NoPath => "there is no path".into(),
            Self::Exists { .. } => "it already exists".into(),
        }
    }
}

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh hidden name beside `file`: `.NAME.WHAT-PID-N`.
fn sibling(file: &Path, what: &str) -> PathBuf {
    let dir = folder_of(file);
    let name = file
        .file_name()
        .map_or_else(|| "scenario".into(), |n| n.to_string_lossy().into_owned());
    dir.join(format!(
        ".{name}.{what}-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ))
}

/// The folder a file is in (`.` for a bare name).
fn folder_of(file: &Path) -> PathBuf {
    match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The file a path really names: symbolic links followed, even to a file that does not exist
/// yet (a dangling link is written through, and stays a link). At most 40 links are followed,
/// as the kernel does.
#[must_use]
pub fn real_path(file: &Path) -> PathBuf {
    let mut current = file.to_path_buf();
    for _ in 0..40 {
        let is_link = std::fs::symlink_metadata(&current).is_ok_and(|m| m.file_type().is_symlink());
        if !is_link {
            return current;
        }
        let Ok(target) = std::fs::read_link(&current) else {
            return current;
        };
        current = if target.is_absolute() {
            target
        } else {
            folder_of(&current).join(target)
        };
    }
    current
}

/// An advisory lock on a file's folder, held while a save checks the file on disk and replaces
/// it. Released on drop.
#[derive(Debug)]
pub struct SaveLock {
    _folder: Option<std::fs::File>,
}

impl SaveLock {
    /// How long to wait for another instance to finish its save.
    const WAIT: Duration = Duration::from_secs(5);

    /// Locks the folder of `file` (its real path: see [`real_path`]), waiting up to five
    /// seconds for another writer. Where the file system has no locks, saving goes on
    /// without one.
    ///
    /// # Errors
    /// [`SaveError::Io`] when another writer holds the lock for longer than that.
    pub fn acquire(file: &Path) -> Result<Self, SaveError> {
        let dir = folder_of(file);
        let Ok(folder) = std::fs::File::open(&dir) else {
            // No folder to lock (it does not exist): the write will fail and say why.
            return Ok(Self { _folder: None });
        };
        let start = Instant::now();
        loop {
            match folder.try_lock() {
                Ok(()) => {
                    return Ok(Self {
                        _folder: Some(folder),
                    });
                }
                Err(std::fs::TryLockError::WouldBlock) if start.elapsed() < Self::WAIT => {
                    std::thread::sleep(Duration::from_millis(20));
                }
                Err(std::fs::TryLockError::WouldBlock) => {
                    return Err(SaveError::Io {
                        file: file.to_path_buf(),
                        reason: "another program has been saving in its folder for 5 s; try again"
                            .into(),
                    });
                }
                Err(std::fs::TryLockError::Error(_)) => return Ok(Self { _folder: None }),
            }
        }
    }
}

/// What a save found on disk at the path it writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OnDisk {
    /// Nothing there.
    Missing,
    /// A file with this text (None: not readable as text, so certainly not what was loaded).
    File {
        /// Its text, when it reads as UTF-8 text within the size limit.
        text: Option<String>,
        /// No write permission for anyone.
        read_only: bool,
    },
}

/// Looks at the file at `real` (a real path: see [`real_path`]).
#[must_use]
pub fn on_disk(real: &Path) -> OnDisk {
    match std::fs::metadata(real) {
        Err(_) => OnDisk::Missing,
        Ok(meta) => OnDisk::File {
            text: crate::input::file_read::read_text(real).ok(),
            read_only: meta.permissions().readonly(),
        },
    }
}

/// Writes `text` to `file` so that either the whole new text is in place afterwards or the old
/// file is untouched, and the file stays what it was: a symbolic link is followed and kept, the
/// mode, owner and group are kept, hard links stay linked. Takes no lock; see [`SaveLock`].
///
/// # Errors
/// [`SaveError::Io`] with the reason, after removing any temporary file.
pub fn write_atomically(file: &Path, text: &str) -> Result<(), SaveError> {
    let real = real_path(file);
    let io = |e: std::io::Error| SaveError::Io {
        file: file.to_path_buf(),
        reason: e.to_string(),
    };
    let meta = std::fs::metadata(&real).ok();
    if let Some(meta) = &meta {
        if meta.is_dir() {
            return Err(SaveError::Io {
                file: file.to_path_buf(),
                reason: "it is a folder".into(),
            });
        }
        if !meta.is_file() {
            return Err(SaveError::Io {
                file: file.to_path_buf(),
                reason: "it is not a regular file".into(),
            });
        }
        if links(meta) > 1 {
            return write_in_place(file, &real, text);
        }
    }
    match replace_by_rename(&real, text, meta.as_ref()) {
        Ok(Replaced::Done) => Ok(()),
        Ok(Replaced::OwnerNotKept) => write_in_place(file, &real, text),
        Err(e) => Err(io(e)),
    }
}

#[cfg(unix)]
fn links(meta: &std::fs::Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::nlink(meta)
}

#[cfg(not(unix))]
fn links(_meta: &std::fs::Metadata) -> u64 {
    1
}

enum Replaced {
    Done,
    /// The temporary file could not be given the original's owner or group; nothing was
    /// replaced.
    OwnerNotKept,
}

/// Temporary file, then rename. The temporary file is created readable by its owner only and
/// gets the original's owner, group and mode before it takes the original's place.
fn replace_by_rename(
    real: &Path,
    text: &str,
    original: Option<&std::fs::Metadata>,
) -> std::io::Result<Replaced> {
    let tmp = sibling(real, "tmp");
    let result = (|| {
        let mut options = std::fs::OpenOptions::new();
        options.write(true).create_new(true);
        #[cfg(unix)]
        if original.is_some() {
            std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
        }
        let mut f = options.open(&tmp)?;
        if let Some(meta) = original {
            if !keep_owner(&f, meta) {
                return Ok(Replaced::OwnerNotKept);
            }
            f.set_permissions(meta.permissions())?;
        }
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, real)?;
        sync_folder(real);
        Ok(Replaced::Done)
    })();
    if !matches!(result, Ok(Replaced::Done)) {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Gives `f` the owner and group of `meta`'s file; false when that is not allowed.
#[cfg(unix)]
fn keep_owner(f: &std::fs::File, meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt as _;
    let Ok(now) = f.metadata() else { return false };
    if now.uid() == meta.uid() && now.gid() == meta.gid() {
        return true;
    }
    std::os::unix::fs::fchown(f, Some(meta.uid()), Some(meta.gid())).is_ok()
}

#[cfg(not(unix))]
fn keep_owner(_f: &std::fs::File, _meta: &std::fs::Metadata) -> bool {
    true
}

/// Makes a rename durable: syncs the folder that holds `file` (where the platform allows).
fn sync_folder(file: &Path) {
    if let Ok(dir) = std::fs::File::open(folder_of(file)) {
        let _ = dir.sync_all();
    }
}

/// Rewrites the file itself (same inode: hard links, owner, group, mode and any other
/// attribute stay), after copying the original to a backup beside it (or in the temporary
/// folder). If the rewrite fails, the backup is copied back; the backup is removed once the
/// new text is synced.
fn write_in_place(file: &Path, real: &Path, text: &str) -> Result<(), SaveError> {
    let fail = |reason: String| SaveError::Io {
        file: file.to_path_buf(),
        reason,
    };
    let original = std::fs::read(real).map_err(|e| fail(format!("cannot read it: {e}")))?;
    let backup = make_backup(real, &original)
        .map_err(|e| fail(format!("cannot make a backup before rewriting it: {e}")))?;
    let write = |bytes: &[u8]| -> std::io::Result<()> {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .truncate(true)
            .open(real)?;
        f.write_all(bytes)?;
        f.sync_all()
    };
    match write(text.as_bytes()) {
        Ok(()) => {
            let _ = std::fs::remove_file(&backup);
            Ok(())
        }
        Err(e) => {
            if write(&original).is_ok() {
                let _ = std::fs::remove_file(&backup);
                Err(fail(e.to_string()))
            } else {
                Err(SaveError::Io {
                    file: file.to_path_buf(),
                    reason: format!(
                        "{e}; the file may be incomplete, its old text is in {}",
                        show_path(&backup)
                    ),
                })
            }
        }
    }
}

fn make_backup(real: &Path, original: &[u8]) -> std::io::Result<PathBuf> {
    let write = |path: &Path| -> std::io::Result<()> {
        let mut options = std::fs::OpenOptions::new();
        options.write(true).create_new(true);
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
        let mut f = options.open(path)?;
        f.write_all(original)?;
        f.sync_all()
    };
    let beside = sibling(real, "backup");
    match write(&beside) {
        Ok(()) => Ok(beside),
        Err(_) => {
            let name = real
                .file_name()
                .map_or_else(|| "scenario".into(), |n| n.to_string_lossy().into_owned());
            let elsewhere = std::env::temp_dir().join(format!(
                "workcell-{name}.backup-{}-{}",
                std::process::id(),
                COUNTER.fetch_add(1, Ordering::Relaxed)
            ));
            write(&elsewhere).map(|()| elsewhere)
        }
    }
}

/// Writes a new file at `file`, never over anything already there (not even a dangling
/// symbolic link): the text goes to a temporary file that is then linked into place, which
/// fails if the name is taken.
///
/// # Errors
/// [`SaveError::Exists`] when something is at `file`, [`SaveError::Io`] when writing fails;
/// nothing is left behind.
pub fn write_new(file: &Path, text: &str) -> Result<(), SaveError> {
    if std::fs::symlink_metadata(file).is_ok() {
        return Err(SaveError::Exists {
            file: file.to_path_buf(),
        });
    }
    let tmp = sibling(file, "tmp");
    let result = (|| {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        drop(f);
        std::fs::hard_link(&tmp, file)
    })();
    let _ = std::fs::remove_file(&tmp);
    let result = match result {
        // A file system without hard links: create the file itself, still never over another.
        Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => (|| {
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(file)?;
            f.write_all(text.as_bytes())?;
            f.sync_all()
        })()
        .map_err(|_| e),
        other => other,
    };
    match result {
        Ok(()) => {
            sync_folder(file);
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(SaveError::Exists {
            file: file.to_path_buf(),
        }),
        Err(e) => Err(SaveError::Io {
            file: file.to_path_buf(),
            reason: e.to_string(),
        }),
    }
}
