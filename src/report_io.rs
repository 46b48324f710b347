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
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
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
    use polars::prelude::*;
    let cols: Vec<Column> = columns
        .iter()
        .map(|(name, data)| Column::new((*name).into(), data.to_vec()))
        .collect();
    let mut df = DataFrame::new_infer_height(cols)
        .map_err(|e| Error::Other(format!("{}: {e}", path.display())))?;
    let mut buf: Vec<u8> = Vec::new();
    ParquetWriter::new(&mut buf)
        .finish(&mut df)
        .map_err(|e| Error::Other(format!("{}: {e}", path.display())))?;
    write_atomic(path, &buf)
}

/// Read the f64 columns of a Parquet file (for tests and for reusing histories).
pub fn read_parquet(path: &Path) -> crate::Result<Vec<(String, Vec<f64>)>> {
    use polars::prelude::*;
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let df = ParquetReader::new(f)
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
