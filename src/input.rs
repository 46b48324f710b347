//! Bounded reading of input files, and the resource limits of the tool (see `docs/limits.md`).
//!
//! Every file the tool reads (components, routes, rules, reports, conditions files, CSV tables,
//! cache and store entries) goes through [`read_bytes`] or [`read_text`]: the path must name a
//! regular file (not a directory, a FIFO, a socket or a device such as `/dev/zero`, which would
//! block or read forever), and the file must be no larger than the limit of its kind. Text must
//! be UTF-8 without NUL bytes; a UTF-8 byte-order mark at the start is accepted and dropped.
//! Each refusal names the file, the line and column where that makes sense, the figure and the
//! limit.

use crate::error::{Error, InputError};
use std::io::Read;
use std::path::Path;

const MIB: u64 = 1024 * 1024;

/// Largest YAML input (component, case, route, rules file), bytes.
pub const MAX_YAML_BYTES: u64 = 16 * MIB;
/// Largest JSON input (report, conditions file, plan), bytes.
pub const MAX_JSON_BYTES: u64 = 256 * MIB;
/// Largest CSV table (load series, measured profile, spectrum), bytes.
pub const MAX_CSV_BYTES: u64 = 256 * MIB;
/// Largest cache or store entry, bytes.
pub const MAX_CACHE_ENTRY_BYTES: u64 = 64 * MIB;
/// Deepest nesting of YAML collections (mappings and sequences) in an input file. The deepest
/// built-in file nests 4 levels.
pub const MAX_YAML_DEPTH: usize = 64;
/// Memory budget of one working array sized from the inputs (e.g. a range–mean matrix), bytes.
pub const MEMORY_BUDGET_BYTES: u64 = 1024 * MIB;

/// Human figure of a byte count: "16 MiB", "45.2 GiB", "812 bytes".
pub fn bytes_text(n: u64) -> String {
    const GIB: f64 = (1024 * MIB) as f64;
    let x = n as f64;
    if x >= GIB {
        format!("{:.1} GiB", x / GIB)
    } else if n >= MIB {
        format!("{:.1} MiB", x / MIB as f64)
    } else if n >= 1024 {
        format!("{:.1} KiB", x / 1024.0)
    } else {
        format!("{n} bytes")
    }
}

/// Refuse an allocation of `bytes` (from `what`) beyond [`MEMORY_BUDGET_BYTES`]. `bytes` is a
/// float so that an overflowing product is caught too.
pub fn check_budget(bytes: f64, what: &str) -> Result<(), String> {
    if bytes.is_finite() && bytes <= MEMORY_BUDGET_BYTES as f64 {
        Ok(())
    } else {
        let need = if bytes.is_finite() && bytes < u64::MAX as f64 {
            bytes_text(bytes as u64)
        } else {
            format!("{bytes:.2e} bytes")
        };
        Err(format!(
            "{what} would need {need}, beyond the memory budget of {}",
            bytes_text(MEMORY_BUDGET_BYTES)
        ))
    }
}

/// What kind of file is at `path` when it is not a regular file, for messages.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
    }
    "not a regular file"
}

/// Check that `path` is a regular file of at most `limit` bytes (without opening it, so that a
/// FIFO does not block). Returns its size.
pub fn check_regular(path: &Path, limit: u64) -> Result<u64, Error> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        return Err(
            InputError::new(format!("is {}; expected a regular file", kind_of(&meta)))
                .in_file(path)
                .into(),
        );
    }
    if meta.len() > limit {
        return Err(too_large(path, meta.len(), limit));
    }
    Ok(meta.len())
}

fn too_large(path: &Path, len: u64, limit: u64) -> Error {
    InputError::new(format!(
        "the file has {} ({len} bytes), beyond the limit of {} for this kind of input",
        bytes_text(len),
        bytes_text(limit)
    ))
    .in_file(path)
    .into()
}

/// Read a regular file of at most `limit` bytes.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, Error> {
    check_regular(path, limit)?;
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    // The file may have been replaced or grown since the check: read at most limit + 1 bytes.
    let mut buf = Vec::new();
    f.take(limit + 1)
        .read_to_end(&mut buf)
        .map_err(|e| Error::io(path, e))?;
    if buf.len() as u64 > limit {
        return Err(too_large(path, buf.len() as u64, limit));
    }
    Ok(buf)
}

/// Read a regular UTF-8 text file of at most `limit` bytes (see [`text_from_bytes`]).
pub fn read_text(path: &Path, limit: u64) -> Result<String, Error> {
    let bytes = read_bytes(path, limit)?;
    text_from_bytes(bytes, path)
}

/// 1-based line and column (in characters) of byte offset `at` of `bytes`.
pub fn line_col(bytes: &[u8], at: usize) -> (usize, usize) {
    let head = &bytes[..at.min(bytes.len())];
    let line = head.iter().filter(|&&b| b == b'\n').count() + 1;
    let start = head.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let col = String::from_utf8_lossy(&head[start..]).chars().count() + 1;
    (line, col)
}

/// Text of an input file: UTF-8 (a byte-order mark at the start is dropped), no NUL bytes.
/// Errors name the line and column of the first offending byte.
pub fn text_from_bytes(mut bytes: Vec<u8>, origin: &Path) -> Result<String, Error> {
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        bytes.drain(..3);
    }
    if let Some(i) = bytes.iter().position(|&b| b == 0) {
        let (l, c) = line_col(&bytes, i);
        return Err(InputError::new(
            "NUL byte in the file; expected text (is this a binary file?)",
        )
        .in_file(origin)
        .at(l, c)
        .into());
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.into_bytes();
        let (l, c) = line_col(&bytes, at);
        let shown: Vec<String> = bytes[at..bytes.len().min(at + 4)]
            .iter()
            .map(|b| format!("{b:#04x}"))
            .collect();
        Error::from(
            InputError::new(format!(
                "not valid UTF-8 (bytes {}); save the file as UTF-8",
                shown.join(" ")
            ))
            .in_file(origin)
            .at(l, c),
        )
    })
}

/// Check text that did not come from a file (a built-in, a fuzz input) as [`text_from_bytes`]
/// does; a leading byte-order mark is dropped.
pub fn clean_text<'t>(text: &'t str, origin: &Path) -> Result<&'t str, Error> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some(i) = text.find('\0') {
        let (l, c) = line_col(text.as_bytes(), i);
        return Err(InputError::new(
            "NUL byte in the file; expected text (is this a binary file?)",
        )
        .in_file(origin)
        .at(l, c)
        .into());
    }
    Ok(text)
}

/// Largest number of worker threads: 4 per core, at most 256.
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores).min(256)
}

/// Check `--threads`: 1 ..= [`max_threads`].
pub fn check_threads(n: usize) -> Result<(), Error> {
    let max = max_threads();
    if n == 0 || n > max {
        return Err(InputError::new(format!(
            "must be in [1, {max}] (4 per core of this machine, at most 256)"
        ))
        .field("--threads")
        .value(n)
        .into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("axlelife-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    #[test]
    fn refuses_devices_directories_and_large_files() {
        #[cfg(unix)]
        {
            let e = read_bytes(Path::new("/dev/zero"), MAX_YAML_BYTES).unwrap_err();
            assert!(e.to_string().contains("character device"), "{e}");
        }
        let e = read_bytes(&std::env::temp_dir(), MAX_YAML_BYTES).unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
        let p = tmp("big.txt", &[b'a'; 2000]);
        let e = read_bytes(&p, 1000).unwrap_err().to_string();
        assert!(e.contains("2.0 KiB") && e.contains("1000 bytes"), "{e}");
        assert_eq!(read_bytes(&p, 2000).unwrap().len(), 2000);
    }

    #[test]
    fn text_errors_are_located() {
        let p = Path::new("t.yaml");
        let e = text_from_bytes(b"a: 1\nb: x\0y\n".to_vec(), p).unwrap_err();
        assert!(e.to_string().starts_with("t.yaml:2:5: NUL"), "{e}");
        let e = text_from_bytes(b"a: 1\n\nc: \xff\n".to_vec(), p).unwrap_err();
        assert!(
            e.to_string().starts_with("t.yaml:3:4: not valid UTF-8"),
            "{e}"
        );
        assert_eq!(
            text_from_bytes(b"\xEF\xBB\xBFa: 1\n".to_vec(), p).unwrap(),
            "a: 1\n"
        );
        assert_eq!(clean_text("\u{feff}a: 1", p).unwrap(), "a: 1");
    }

    #[test]
    fn budget_names_figure_and_limit() {
        let e = check_budget(45e9, "the matrix").unwrap_err();
        assert!(e.contains("41.9 GiB") && e.contains("1.0 GiB"), "{e}");
        assert!(check_budget(f64::INFINITY, "x").is_err());
        assert!(check_budget(1e6, "x").is_ok());
    }
}
