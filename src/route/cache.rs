//! On-disk cache of condition results: a directory with one file per condition id,
//! `<id>.json`, written atomically (temporary file in the same directory + rename, so an
//! interrupted run never leaves a half entry under a final name) and checked on read.
//!
//! File format: a header line `axlelife-condition v1 sha256=<hex of the body>` followed by the
//! body, the [`ConditionResult`] as JSON. A read verifies the checksum, the id and the tool
//! version; an entry that fails is reported as [`Lookup::Corrupt`] and recomputed (then
//! overwritten). The id already covers every input of the simulation and the tool version
//! ([`super::condition::Condition::id`]), so a hit is always valid for the condition asked for.

use super::condition::ConditionResult;
use super::{sha256_hex, MODEL_REVISION, TOOL_VERSION};
use crate::error::Error;
use std::path::{Path, PathBuf};

const MAGIC: &str = "axlelife-condition v1 sha256=";

/// A cache directory.
#[derive(Debug, Clone)]
pub struct Cache {
    pub dir: PathBuf,
}

/// Result of a look-up.
#[derive(Debug)]
pub enum Lookup {
    Hit(Box<ConditionResult>),
    Miss,
    /// The entry exists but cannot be trusted (reason).
    Corrupt(String),
}

impl Cache {
    /// Open (and create) a cache directory.
    pub fn open(dir: &Path) -> Result<Self, Error> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        Ok(Cache {
            dir: dir.to_path_buf(),
        })
    }

    pub fn path_of(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.json"))
    }

    /// Look up a condition id.
    pub fn get(&self, id: &str) -> Lookup {
        let p = self.path_of(id);
        // An entry must be a regular file of bounded size: a FIFO or a device under an
        // entry's name would block or read forever. Such an entry is skipped (reported as
        // corrupt and recomputed).
        let bytes = match crate::input::read_bytes(&p, crate::input::MAX_CACHE_ENTRY_BYTES) {
            Ok(b) => b,
            Err(Error::Io { source, .. }) if source.kind() == std::io::ErrorKind::NotFound => {
                return Lookup::Miss
            }
            Err(Error::Io { source, .. }) => {
                return Lookup::Corrupt(format!("unreadable: {source}"))
            }
            Err(Error::Input(v)) => {
                return Lookup::Corrupt(v.first().map_or_else(String::new, |e| e.message.clone()))
            }
            Err(e) => return Lookup::Corrupt(e.to_string()),
        };
        match decode(&bytes) {
            Ok(r) if r.id != id => Lookup::Corrupt(format!("holds condition {}", r.id)),
            Ok(r) if r.tool_version != TOOL_VERSION => {
                Lookup::Corrupt(format!("written by version {}", r.tool_version))
            }
            Ok(r) if r.model_revision != MODEL_REVISION => Lookup::Corrupt(format!(
                "written by model revision {} (this build: {MODEL_REVISION})",
                r.model_revision
            )),
            Ok(r) => Lookup::Hit(Box::new(r)),
            Err(why) => Lookup::Corrupt(why),
        }
    }

    /// Store a result under its id (atomically). An entry path that is not a regular file (a
    /// FIFO or device someone put there) is never replaced: the result is then not cached.
    pub fn put(&self, r: &ConditionResult) -> Result<(), Error> {
        let p = self.path_of(&r.id);
        if crate::report_io::not_a_regular_file(&p).is_some() {
            return Ok(());
        }
        crate::report_io::write_atomic(&p, &encode(r))
    }
}

/// Header + JSON body.
pub fn encode(r: &ConditionResult) -> Vec<u8> {
    let body = serde_json::to_string(r).expect("a condition result serialises");
    let mut out = format!("{MAGIC}{}\n", sha256_hex(body.as_bytes())).into_bytes();
    out.extend_from_slice(body.as_bytes());
    out
}

/// Check and parse an entry.
pub fn decode(bytes: &[u8]) -> Result<ConditionResult, String> {
    let nl = bytes
        .iter()
        .position(|&b| b == b'\n')
        .ok_or("no header line")?;
    let header = std::str::from_utf8(&bytes[..nl]).map_err(|_| "header is not text")?;
    let sum = header.strip_prefix(MAGIC).ok_or("unknown header")?;
    let body = &bytes[nl + 1..];
    if sha256_hex(body) != sum {
        return Err("checksum mismatch".into());
    }
    serde_json::from_slice(body).map_err(|e| format!("unparsable body: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route::condition::ConditionResult;

    fn result(id: &str) -> ConditionResult {
        ConditionResult {
            id: id.into(),
            tool_version: TOOL_VERSION.into(),
            model_revision: MODEL_REVISION,
            window_s: 0.5,
            window_km: 0.03,
            inner_revolutions: 12.0,
            cage_to_inner_ratio: 0.43,
            time_step_s: 4e-5,
            steps: 10,
            output_rate_hz: 4000.0,
            inner_loads_from_model: true,
            positions: vec![-1, 0, 1],
            bearings: Vec::new(),
            wheels: Vec::new(),
            numerical_health: crate::dynamics::health::HealthMonitor::new(Vec::new(), 0.0)
                .report(4e-5),
            wall_time_s: 1.0,
        }
    }

    #[test]
    fn round_trip_miss_and_corruption() {
        let dir = tempfile::tempdir().unwrap();
        let c = Cache::open(dir.path()).unwrap();
        assert!(matches!(c.get("abc"), Lookup::Miss));
        c.put(&result("abc")).unwrap();
        match c.get("abc") {
            Lookup::Hit(r) => assert_eq!(*r, result("abc")),
            other => panic!("{other:?}"),
        }
        // No temporary file is left behind.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1);
        // A flipped byte in the body fails the checksum.
        let p = c.path_of("abc");
        let mut bytes = std::fs::read(&p).unwrap();
        let n = bytes.len();
        bytes[n - 5] ^= 1;
        std::fs::write(&p, &bytes).unwrap();
        assert!(matches!(c.get("abc"), Lookup::Corrupt(ref w) if w.contains("checksum")));
        // A truncated entry (as after a crash without the atomic rename) is corrupt too.
        std::fs::write(&p, &bytes[..n / 2]).unwrap();
        assert!(matches!(c.get("abc"), Lookup::Corrupt(_)));
        // An entry under the wrong name.
        std::fs::write(c.path_of("xyz"), encode(&result("abc"))).unwrap();
        assert!(matches!(c.get("xyz"), Lookup::Corrupt(ref w) if w.contains("abc")));
    }
}
