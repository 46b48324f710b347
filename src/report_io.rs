//! Atomic file writing: a temporary file in the same directory, flushed, then renamed, so that an
//! interrupted run never leaves a half-written file under the final name.

use crate::Error;
use std::io::Write;
use std::path::Path;

pub fn write_atomic(path: &Path, bytes: &[u8]) -> crate::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(temp_name(&name));
    let write = || -> std::io::Result<()> {
        // create_new: never share a temporary file with another writer.
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    if path.is_dir() {
        return Err(crate::InputError::new(
            "is a directory; give a file name for the output".to_string(),
        )
        .in_file(path)
        .into());
    }
    if let Some(kind) = not_a_regular_file(path) {
        return Err(crate::InputError::new(format!(
            "is {kind}; an output is written to a new path or over a regular file, never over \
             anything else"
        ))
        .in_file(path)
        .into());
    }
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// Refuse an output path that is one of the command's input files (named by `inputs`; names
/// that are not existing files, such as built-in names, are skipped): the output would replace
/// the input. A new output path is never an input.
pub fn check_not_an_input(out: &Path, flag: &str, inputs: &[&Path]) -> crate::Result<()> {
    let Ok(o) = std::fs::canonicalize(out) else {
        return Ok(());
    };
    for i in inputs {
        if std::fs::canonicalize(i).is_ok_and(|c| c == o) {
            return Err(crate::InputError::new(format!(
                "is also an input of this command ({}); the output would replace it: choose \
                 another path",
                i.display()
            ))
            .field(flag)
            .value(out.display())
            .into());
        }
    }
    Ok(())
}

/// What `path` is when it exists and is not a regular file (a device node, FIFO, socket or
/// symbolic link), as words for a message; `None` for a regular file, a directory (refused
/// separately) or a new path. The atomic write renames a temporary file over the path, which
/// would replace such a node (as root, `--junit /dev/null` would delete the system's
/// `/dev/null`), so outputs never go there.
pub fn not_a_regular_file(path: &Path) -> Option<&'static str> {
    let m = std::fs::symlink_metadata(path).ok()?;
    let t = m.file_type();
    if t.is_file() || t.is_dir() {
        return None;
    }
    if t.is_symlink() {
        return Some("a symbolic link (write to the file it points to instead)");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if t.is_socket() {
            return Some("a socket");
        }
        if t.is_block_device() || t.is_char_device() {
            return Some("a device node");
        }
    }
    Some("not a regular file")
}

/// Check before any work that `path` can be written as an output file: not a directory, in a
/// folder that exists. `flag` names the option in the message.
pub fn check_output_file(path: &Path, flag: &str) -> crate::Result<()> {
    let err = |why: String| -> Error {
        crate::InputError::new(why)
            .field(flag)
            .value(path.display())
            .into()
    };
    if path.is_dir() {
        return Err(err(
            "is a directory; give a file name for the output (e.g. DIR/result.csv)".into(),
        ));
    }
    if let Some(kind) = not_a_regular_file(path) {
        return Err(err(format!(
            "is {kind}; an output is written to a new path or over a regular file (the output \
             replaces the file at that path, so a device, FIFO, socket or link is refused)"
        )));
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(err(format!(
            "the folder {} does not exist (or is not a directory); create it first",
            parent.display()
        )));
    }
    Ok(())
}

/// Check before any work that `dir` can take output: it is a directory, or its nearest existing
/// ancestor is one (so that it can be created), and a file can be created there. Nothing is
/// created (a failing run leaves no empty folder). `flag` names the option in the message.
pub fn check_output_dir(dir: &Path, flag: &str) -> crate::Result<()> {
    let err = |why: String| -> Error {
        crate::InputError::new(why)
            .field(flag)
            .value(dir.display())
            .into()
    };
    if let Ok(m) = std::fs::metadata(dir) {
        if !m.is_dir() {
            return Err(err(
                "exists and is not a directory; give a directory for the output files".into(),
            ));
        }
    }
    let mut existing = dir;
    while !existing.exists() {
        existing = match existing.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if existing == Path::new(".") {
            break;
        }
    }
    if !existing.is_dir() {
        return Err(err(format!(
            "cannot create the directory: {} is not a directory",
            existing.display()
        )));
    }
    let probe = existing.join(temp_name("probe"));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|e| err(format!("cannot write into {}: {e}", existing.display())))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Prefix of the temporary folder of [`write_folder`] when it moves files one by one.
const FOLDER_TEMP: &str = ".axlelife-out";

/// Write a set of files into `dir` as a unit: `write` puts them into a staging folder beside
/// `dir` (same file system), the files of `dir` that `write` did not write are hard-linked
/// into it (so they stay), and the staging folder is exchanged with `dir` in one atomic rename
/// (Linux `renameat2(RENAME_EXCHANGE)`). At every instant `dir` is then the whole old folder
/// or the whole new one, also when the process is killed; the old folder, now under the
/// staging name, is removed. A failure before the exchange (a full disk) leaves `dir` as it
/// was. Where the exchange is not available (another OS, a file system without it, `dir` the
/// working directory or above it, or a mount point) the files are moved into `dir` one by one
/// after all are complete, which keeps an earlier report whole on a failure but
/// not on a kill during the moves. Staging and temporary names of killed writes are removed
/// first (see [`is_abandoned`]).
pub fn write_folder(
    dir: &Path,
    write: impl FnOnce(&Path) -> crate::Result<()>,
) -> crate::Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    remove_abandoned(dir);
    let Some((abs, parent)) = swappable(dir) else {
        return write_in_place(dir, write);
    };
    remove_abandoned(&parent);
    let name = abs
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let stage = parent.join(temp_name(&name));
    if std::fs::create_dir(&stage).is_err() {
        return write_in_place(dir, write);
    }
    let staged = stage_folder(&abs, &stage, write);
    let done = staged.and_then(|()| match exchange(&stage, &abs) {
        // `stage` now holds the old folder.
        Ok(()) => Ok(()),
        Err(_) => move_into(&stage, &abs),
    });
    let _ = std::fs::remove_dir_all(&stage);
    done
}

/// The folder `dir` resolved (links followed: the folder itself is exchanged, not a link to
/// it) and its parent, when it can be exchanged with a sibling: the parent is a writable
/// folder, and `dir` is not the working directory or one of its ancestors (a shell standing in
/// it would be left in the removed old folder).
fn swappable(dir: &Path) -> Option<(std::path::PathBuf, std::path::PathBuf)> {
    if !cfg!(all(target_os = "linux", target_env = "gnu")) {
        return None;
    }
    let abs = std::fs::canonicalize(dir).ok()?;
    let cwd = std::env::current_dir()
        .ok()
        .and_then(|c| std::fs::canonicalize(c).ok())?;
    if cwd.starts_with(&abs) {
        return None;
    }
    let parent = abs.parent()?.to_path_buf();
    let meta = std::fs::metadata(&parent).ok()?;
    (meta.is_dir() && !meta.permissions().readonly()).then_some((abs, parent))
}

/// Write the new files into the new folder `stage` (given `dir`'s permissions) and hard-link
/// the other entries of `dir` into it. On an error `stage` is left for the caller to remove.
fn stage_folder(
    dir: &Path,
    stage: &Path,
    write: impl FnOnce(&Path) -> crate::Result<()>,
) -> crate::Result<()> {
    if let Ok(m) = std::fs::metadata(dir) {
        let _ = std::fs::set_permissions(stage, m.permissions());
    }
    write(stage)?;
    link_missing(dir, stage)
}

/// Hard-link (or copy, where links are refused) every entry of `from` that `to` lacks into
/// `to`, folders recursively, symbolic links as links; temporary names are skipped.
fn link_missing(from: &Path, to: &Path) -> crate::Result<()> {
    for e in std::fs::read_dir(from).map_err(|e| Error::io(from, e))? {
        let e = e.map_err(|e| Error::io(from, e))?;
        let name = e.file_name();
        if is_temp_name(&name.to_string_lossy()) {
            continue;
        }
        let (src, dst) = (e.path(), to.join(&name));
        if std::fs::symlink_metadata(&dst).is_ok() {
            continue; // written by this run: the new one replaces it
        }
        let t = e.file_type().map_err(|e| Error::io(&src, e))?;
        let linked = if t.is_dir() {
            std::fs::create_dir(&dst).map_err(|e| Error::io(&dst, e))?;
            link_missing(&src, &dst)?;
            Ok(())
        } else if t.is_symlink() {
            copy_symlink(&src, &dst)
        } else {
            std::fs::hard_link(&src, &dst).or_else(|_| std::fs::copy(&src, &dst).map(|_| ()))
        };
        linked.map_err(|e| Error::io(&dst, e))?;
    }
    Ok(())
}

#[cfg(unix)]
fn copy_symlink(src: &Path, dst: &Path) -> std::io::Result<()> {
    std::os::unix::fs::symlink(std::fs::read_link(src)?, dst)
}

#[cfg(not(unix))]
fn copy_symlink(src: &Path, dst: &Path) -> std::io::Result<()> {
    std::fs::copy(src, dst).map(|_| ())
}

/// Exchange the folders `a` and `b` atomically (`renameat2(RENAME_EXCHANGE)`, Linux 3.15+,
/// on file systems that support it): each path names the other's folder afterwards.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    const AT_FDCWD: i32 = -100;
    const RENAME_EXCHANGE: u32 = 2;
    unsafe extern "C" {
        fn renameat2(
            olddirfd: i32,
            oldpath: *const std::ffi::c_char,
            newdirfd: i32,
            newpath: *const std::ffi::c_char,
            flags: u32,
        ) -> i32;
    }
    let a = std::ffi::CString::new(a.as_os_str().as_bytes())?;
    let b = std::ffi::CString::new(b.as_os_str().as_bytes())?;
    // SAFETY: glibc's renameat2 with two NUL-terminated paths that live across the call.
    let r = unsafe { renameat2(AT_FDCWD, a.as_ptr(), AT_FDCWD, b.as_ptr(), RENAME_EXCHANGE) };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::ErrorKind::Unsupported.into())
}

/// The fallback of [`write_folder`]: stage inside `dir`, then move the files one by one.
fn write_in_place(dir: &Path, write: impl FnOnce(&Path) -> crate::Result<()>) -> crate::Result<()> {
    let tmp = dir.join(temp_name(FOLDER_TEMP));
    std::fs::create_dir(&tmp).map_err(|e| Error::io(&tmp, e))?;
    let moved = write(&tmp).and_then(|()| move_into(&tmp, dir));
    let _ = std::fs::remove_dir_all(&tmp);
    moved
}

/// Move every entry of the complete folder `from` to the same name in `dir` (each a rename;
/// a sub-folder replaces the old one as a whole).
fn move_into(from: &Path, dir: &Path) -> crate::Result<()> {
    let mut names: Vec<std::ffi::OsString> = std::fs::read_dir(from)
        .map_err(|e| Error::io(from, e))?
        .filter_map(|e| e.ok().map(|e| e.file_name()))
        .collect();
    names.sort();
    for n in names {
        let to = dir.join(&n);
        if to.is_dir() {
            std::fs::remove_dir_all(&to).map_err(|e| Error::io(&to, e))?;
        }
        std::fs::rename(from.join(&n), &to).map_err(|e| Error::io(&to, e))?;
    }
    Ok(())
}

/// A temporary file of `write_atomic` left behind by a killed writer: `.<name>.tmp.<…>`.
pub fn is_temp_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp.")
}

/// Age beyond which a temporary file in a cache or store is certainly abandoned: an entry is
/// written and renamed within milliseconds, so one this old belongs to a killed writer.
pub const STALE_TEMP_AGE: std::time::Duration = std::time::Duration::from_secs(3600);

/// Delete the temporary files in `dir` older than `age` (by modification time); returns how many
/// were deleted and how many younger ones were kept (a writer may still be using those).
pub fn remove_stale_temp_files(dir: &Path, age: std::time::Duration) -> (usize, usize) {
    let (mut removed, mut kept) = (0, 0);
    let Ok(entries) = std::fs::read_dir(dir) else {
        return (0, 0);
    };
    let now = std::time::SystemTime::now();
    for e in entries.filter_map(|e| e.ok()) {
        if !is_temp_name(&e.file_name().to_string_lossy()) {
            continue;
        }
        let old = e
            .metadata()
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| now.duration_since(t).ok())
            .is_some_and(|d| d >= age);
        if old && std::fs::remove_file(e.path()).is_ok() {
            removed += 1;
        } else {
            kept += 1;
        }
    }
    (removed, kept)
}

/// Whether a temporary name (`.<name>.tmp.<host>.<pid>.…`) belongs to a killed writer: its
/// process no longer runs on this host, or (written elsewhere) it is older than
/// [`STALE_TEMP_AGE`].
pub fn is_abandoned(name: &str, modified: Option<std::time::SystemTime>) -> bool {
    let Some(i) = name.find(".tmp.") else {
        return false;
    };
    if !name.starts_with('.') {
        return false;
    }
    let mut parts = name[i + 5..].split('.');
    let (host, pid) = (
        parts.next(),
        parts.next().and_then(|p| p.parse::<u32>().ok()),
    );
    if let (Some(h), Some(pid)) = (host, pid) {
        if h == host_tag() && Path::new("/proc/self").exists() {
            return pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists();
        }
    }
    modified
        .and_then(|t| std::time::SystemTime::now().duration_since(t).ok())
        .is_some_and(|d| d >= STALE_TEMP_AGE)
}

/// Remove the abandoned temporary files and folders in `dir` (best effort); returns how many.
pub fn remove_abandoned(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut n = 0;
    for e in entries.filter_map(|e| e.ok()) {
        let name = e.file_name().to_string_lossy().into_owned();
        let meta = e.metadata().ok();
        if !is_abandoned(&name, meta.as_ref().and_then(|m| m.modified().ok())) {
            continue;
        }
        let p = e.path();
        let gone = if meta.is_some_and(|m| m.is_dir()) {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
        n += usize::from(gone.is_ok());
    }
    n
}

/// Name of the temporary file for `name`: `.<name>.tmp.<host>.<pid>.<nanos>.<counter>`, unique
/// across threads, processes and machines sharing a directory (two nodes of a cluster writing
/// to one network store can have the same pid).
fn temp_name(name: &str) -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    format!(
        ".{name}.tmp.{}.{}.{nanos:x}.{n}",
        host_tag(),
        std::process::id()
    )
}

/// Host name for temporary-file names (letters, digits and '-' only; "host" when unknown).
fn host_tag() -> &'static str {
    static TAG: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TAG.get_or_init(|| {
        let raw = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .ok()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .or_else(|| std::env::var("COMPUTERNAME").ok())
            .unwrap_or_default();
        let tag: String = raw
            .trim()
            .chars()
            .filter(|c| c.is_ascii_alphanumeric() || *c == '-')
            .take(32)
            .collect();
        if tag.is_empty() {
            "host".into()
        } else {
            tag
        }
    })
}

/// Write named f64 columns of equal length as a Parquet file (polars), atomically.
pub fn write_parquet(path: &Path, columns: &[(&str, &[f64])]) -> crate::Result<()> {
    let buf =
        parquet_bytes(columns).map_err(|e| Error::Other(format!("{}: {e}", path.display())))?;
    write_atomic(path, &buf)
}

/// The bytes of [`write_parquet`]'s file (for the Python package's DataFrames).
pub fn parquet_bytes(columns: &[(&str, &[f64])]) -> Result<Vec<u8>, String> {
    use polars::prelude::*;
    let cols: Vec<Column> = columns
        .iter()
        .map(|(name, data)| Column::new((*name).into(), data.to_vec()))
        .collect();
    let mut df = DataFrame::new_infer_height(cols).map_err(|e| e.to_string())?;
    let mut buf: Vec<u8> = Vec::new();
    ParquetWriter::new(&mut buf)
        .finish(&mut df)
        .map_err(|e| e.to_string())?;
    Ok(buf)
}

/// Read the f64 columns of a Parquet file (for tests and for reusing histories).
pub fn read_parquet(path: &Path) -> crate::Result<Vec<(String, Vec<f64>)>> {
    use polars::prelude::*;
    let bytes = crate::input::read_bytes(path, crate::input::MAX_CSV_BYTES)?;
    let df = ParquetReader::new(std::io::Cursor::new(bytes))
        .finish()
        .map_err(|e| Error::Other(format!("{}: {e}", path.display())))?;
    let mut out = Vec::new();
    for c in df.columns() {
        let s = c
            .as_materialized_series()
            .f64()
            .map_err(|e| Error::Other(format!("{}: {e}", path.display())))?;
        out.push((c.name().to_string(), s.into_no_null_iter().collect()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folder_is_written_as_a_unit() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r");
        write_folder(&out, |t| {
            write_atomic(&t.join("a.txt"), b"old a")?;
            write_atomic(&t.join("b.txt"), b"old b")
        })
        .unwrap();
        // A failing write (as on a full disk) leaves the earlier files as they were.
        let e = write_folder(&out, |t| {
            write_atomic(&t.join("a.txt"), b"new a")?;
            Err(Error::Other("disk full".into()))
        });
        assert!(e.is_err());
        assert_eq!(std::fs::read(out.join("a.txt")).unwrap(), b"old a");
        assert_eq!(std::fs::read(out.join("b.txt")).unwrap(), b"old b");
        // A killed writer's temporary file (pid that does not run) is removed.
        let dead = format!(".x.tmp.{}.{}.0.0", host_tag(), u32::MAX - 1);
        std::fs::write(out.join(&dead), b"half").unwrap();
        write_folder(&out, |t| write_atomic(&t.join("a.txt"), b"new a")).unwrap();
        assert_eq!(std::fs::read(out.join("a.txt")).unwrap(), b"new a");
        let names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    #[test]
    fn folder_is_exchanged_whole_keeping_other_files() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r");
        write_folder(&out, |t| write_atomic(&t.join("a.txt"), b"old a")).unwrap();
        std::fs::write(out.join("mine.txt"), b"the user's").unwrap();
        std::fs::create_dir(out.join("notes")).unwrap();
        std::fs::write(out.join("notes/n.txt"), b"n").unwrap();
        let before = std::fs::metadata(&out).unwrap();
        write_folder(&out, |t| write_atomic(&t.join("a.txt"), b"new a")).unwrap();
        assert_eq!(std::fs::read(out.join("a.txt")).unwrap(), b"new a");
        assert_eq!(std::fs::read(out.join("mine.txt")).unwrap(), b"the user's");
        assert_eq!(std::fs::read(out.join("notes/n.txt")).unwrap(), b"n");
        // A new folder took the old one's place (the exchange), and no staging folder is left.
        if cfg!(all(target_os = "linux", target_env = "gnu")) {
            use std::os::unix::fs::MetadataExt;
            assert_ne!(std::fs::metadata(&out).unwrap().ino(), before.ino());
        }
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["r"], "{names:?}");
    }

    #[cfg(unix)]
    #[test]
    fn a_linked_output_folder_stays_a_link_to_the_new_folder() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real");
        let link = dir.path().join("link");
        write_folder(&real, |t| write_atomic(&t.join("a.txt"), b"old")).unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_folder(&link, |t| write_atomic(&t.join("a.txt"), b"new")).unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(real.join("a.txt")).unwrap(), b"new");
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["link", "real"]);
    }

    #[test]
    fn the_fallback_moves_complete_files_and_keeps_the_old_ones_on_a_failure() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r");
        std::fs::create_dir(&out).unwrap();
        write_in_place(&out, |t| {
            write_atomic(&t.join("a.txt"), b"old a")?;
            write_atomic(&t.join("b.txt"), b"old b")
        })
        .unwrap();
        let e = write_in_place(&out, |t| {
            write_atomic(&t.join("a.txt"), b"new a")?;
            Err(Error::Other("disk full".into()))
        });
        assert!(e.is_err());
        assert_eq!(std::fs::read(out.join("a.txt")).unwrap(), b"old a");
        write_in_place(&out, |t| write_atomic(&t.join("b.txt"), b"new b")).unwrap();
        assert_eq!(std::fs::read(out.join("a.txt")).unwrap(), b"old a");
        assert_eq!(std::fs::read(out.join("b.txt")).unwrap(), b"new b");
        assert_eq!(
            std::fs::read_dir(&out).unwrap().count(),
            2,
            "no staging left"
        );
    }

    #[test]
    fn output_dir_checks() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("file");
        std::fs::write(&f, b"x").unwrap();
        let e = check_output_dir(&f, "--out").unwrap_err().to_string();
        assert!(e.contains("--out") && e.contains("not a directory"), "{e}");
        check_output_dir(&dir.path().join("new/sub"), "--out").unwrap();
        assert!(!dir.path().join("new").exists(), "nothing is created");
        let e = check_output_dir(&f.join("sub"), "--out")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cannot create"), "{e}");
    }
}
