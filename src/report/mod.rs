//! The route life report: `report.json` is the contract with users' scripts and with
//! `axlelife check`. This module holds its types; the writers of the readable forms
//! (Markdown, HTML, tables) live beside it.
//!
//! Versioning: `schema_version` is bumped on any change that removes or renames a field or
//! changes a field's meaning or unit; adding fields does not bump it. Readers refuse versions
//! they do not know.
//!
//! Units are in the field names. Fields documented as *timing* vary between runs of the same
//! inputs and are excluded from the byte-identity guarantee; they all live under `timing`.

pub mod model;

pub use model::*;
pub mod diff;
pub mod fixture;
pub mod html;
pub mod markdown;
mod numerical;
pub mod plot;
pub mod sections;
pub mod signoff;
pub mod tables;
pub mod verify;

/// Write `report.json`, `report.md`, `report.html` and the tables (CSV and Parquet) into `dir`,
/// as a unit ([`crate::report_io::write_folder`]: a failure leaves an earlier report whole).
///
/// The written report is sealed ([`verify::seal`]: coverage and content digest), as the last
/// step, so that `check` can tell an edited or incomplete report.
pub fn write_all(r: &Report, dir: &std::path::Path) -> crate::Result<()> {
    let mut sealed = r.clone();
    verify::seal(&mut sealed);
    let r = &sealed;
    crate::report_io::write_folder(dir, |dir| {
        use crate::report_io::write_atomic;
        let json =
            serde_json::to_string_pretty(r).map_err(|e| crate::Error::Other(e.to_string()))?;
        write_atomic(&dir.join("report.json"), format!("{json}\n").as_bytes())?;
        write_atomic(&dir.join("report.md"), markdown::render(r).as_bytes())?;
        write_atomic(&dir.join("report.html"), html::render(r).as_bytes())?;
        tables::write_all(r, dir)
    })
}
