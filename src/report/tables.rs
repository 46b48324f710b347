//! Tables of a report as CSV and Parquet (polars): conditions, per-bearing life, exceedance.
//!
//! CSV is written by hand (shortest round-trip floats, `,` separated, header line, an empty
//! field for a missing value), Parquet with polars (nulls, booleans, and key-value metadata:
//! units, tool version, input digest); both atomically. Bearing rows and per-row rows are
//! separate tables (`bearings`, `rows`).

use super::{ConditionInfo, Report, WheelRailInfo};
use crate::report_io::write_atomic;
use crate::Error;
use std::path::Path;

/// One column of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Col {
    F64(Vec<f64>),
    /// Floats with missing values (null in Parquet, empty in CSV).
    OptF64(Vec<Option<f64>>),
    U64(Vec<u64>),
    Bool(Vec<bool>),
    Str(Vec<String>),
}

/// A named-column table with Parquet key-value metadata.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    pub columns: Vec<(String, Col)>,
    /// Written into the Parquet footer (`units`, `tool`, `input_digest`, …).
    pub metadata: Vec<(String, String)>,
}

impl Table {
    pub fn f(mut self, name: &str, v: Vec<f64>) -> Self {
        self.columns.push((name.into(), Col::F64(v)));
        self
    }
    pub fn of(mut self, name: &str, v: Vec<Option<f64>>) -> Self {
        self.columns.push((name.into(), Col::OptF64(v)));
        self
    }
    pub fn b(mut self, name: &str, v: Vec<bool>) -> Self {
        self.columns.push((name.into(), Col::Bool(v)));
        self
    }
    /// Add a key-value metadata entry.
    pub fn meta(mut self, key: &str, value: impl Into<String>) -> Self {
        self.metadata.push((key.into(), value.into()));
        self
    }
    /// The metadata every report table carries: tool, model revision, input digest, route, and
    /// the units (from the column-name suffixes).
    pub fn report_meta(
        self,
        tool_version: &str,
        model_revision: u32,
        digest: &str,
        route: &str,
    ) -> Self {
        let units: Vec<String> = self
            .columns
            .iter()
            .filter_map(|(n, _)| unit_of(n).map(|u| format!("{n}={u}")))
            .collect();
        self.meta("tool", format!("axlelife {tool_version}"))
            .meta("model_revision", model_revision.to_string())
            .meta("input_digest", digest)
            .meta("route", route)
            .meta("units", units.join(";"))
    }
    pub fn u(mut self, name: &str, v: Vec<u64>) -> Self {
        self.columns.push((name.into(), Col::U64(v)));
        self
    }
    pub fn s(mut self, name: &str, v: Vec<String>) -> Self {
        self.columns.push((name.into(), Col::Str(v)));
        self
    }

    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| match c {
            Col::F64(v) => v.len(),
            Col::OptF64(v) => v.len(),
            Col::U64(v) => v.len(),
            Col::Bool(v) => v.len(),
            Col::Str(v) => v.len(),
        })
    }

    /// CSV text.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        out.push_str(&names.join(","));
        out.push('\n');
        for i in 0..self.rows() {
            for (j, (_, c)) in self.columns.iter().enumerate() {
                if j > 0 {
                    out.push(',');
                }
                match c {
                    Col::F64(v) => out.push_str(&format!("{}", v[i])),
                    Col::OptF64(v) => {
                        if let Some(x) = v[i] {
                            out.push_str(&format!("{x}"));
                        }
                    }
                    Col::U64(v) => out.push_str(&v[i].to_string()),
                    Col::Bool(v) => out.push_str(if v[i] { "true" } else { "false" }),
                    Col::Str(v) => {
                        let s = &v[i];
                        if s.contains([',', '"', '\n']) {
                            out.push('"');
                            out.push_str(&s.replace('"', "\"\""));
                            out.push('"');
                        } else {
                            out.push_str(s);
                        }
                    }
                }
            }
            out.push('\n');
        }
        out
    }

    /// Parquet bytes.
    pub fn to_parquet(&self) -> crate::Result<Vec<u8>> {
        use polars::prelude::*;
        let cols: Vec<Column> = self
            .columns
            .iter()
            .map(|(n, c)| match c {
                Col::F64(v) => Column::new(n.as_str().into(), v.clone()),
                Col::OptF64(v) => Column::new(n.as_str().into(), v.clone()),
                Col::U64(v) => Column::new(n.as_str().into(), v.clone()),
                Col::Bool(v) => Column::new(n.as_str().into(), v.clone()),
                Col::Str(v) => Column::new(n.as_str().into(), v.clone()),
            })
            .collect();
        let mut df = DataFrame::new_infer_height(cols).map_err(|e| Error::Other(e.to_string()))?;
        let mut buf = Vec::new();
        let kv = (!self.metadata.is_empty()).then(|| {
            polars::io::parquet::write::KeyValueMetadata::from_static(self.metadata.clone())
        });
        ParquetWriter::new(&mut buf)
            .with_key_value_metadata(kv)
            .finish(&mut df)
            .map_err(|e| Error::Other(e.to_string()))?;
        Ok(buf)
    }

    /// Write `<dir>/<stem>.csv` and `<dir>/<stem>.parquet`.
    pub fn write(&self, dir: &Path, stem: &str) -> crate::Result<()> {
        write_atomic(&dir.join(format!("{stem}.csv")), self.to_csv().as_bytes())?;
        write_atomic(&dir.join(format!("{stem}.parquet")), &self.to_parquet()?)
    }
}

/// Unit of a column from its name's suffix (`_km` → km, `_n` → N, …).
fn unit_of(name: &str) -> Option<&'static str> {
    const SUFFIXES: [(&str, &str); 11] = [
        ("_per_1000_km", "1/(1000 km)"),
        ("_per_km", "1/km"),
        ("_kmh", "km/h"),
        ("_km", "km"),
        ("_years", "a"),
        ("_mpa", "MPa"),
        ("_mm", "mm"),
        ("_kg", "kg"),
        ("_pct", "%"),
        ("_n", "N"),
        ("_s", "s"),
    ];
    let name = name.rsplit('.').next().unwrap_or(name);
    SUFFIXES
        .iter()
        .find(|(s, _)| name.ends_with(s))
        .map(|(_, u)| *u)
        .or_else(|| name.ends_with("_m").then_some("m"))
}

/// The conditions table.
pub fn conditions(r: &Report) -> Table {
    let c = &r.conditions;
    Table::default()
        .s("id", c.iter().map(|x| x.id.clone()).collect())
        .s("segment", c.iter().map(|x| x.segment.clone()).collect())
        .s(
            "load_state",
            c.iter().map(|x| x.load_state.clone()).collect(),
        )
        .u(
            "polygon_state",
            c.iter().map(|x| x.polygon_state as u64).collect(),
        )
        .f(
            "polygon_mileage_km",
            c.iter().map(|x| x.polygon_mileage_km).collect(),
        )
        .f(
            "polygon_amplitude_mm",
            c.iter().map(|x| x.polygon_amplitude_mm).collect(),
        )
        .u("seed", c.iter().map(|x| x.seed).collect())
        // Seeds exceed 2^53: as text too, for tools that read every number as a double.
        .s("seed_text", c.iter().map(|x| x.seed.to_string()).collect())
        .f("speed_kmh", c.iter().map(|x| x.speed_kmh).collect())
        .f("payload_kg", c.iter().map(|x| x.payload_kg).collect())
        .of(
            "curve_radius_m",
            c.iter().map(|x| x.curve_radius_m).collect(),
        )
        .of(
            "dipped_joint_spacing_m",
            c.iter().map(|x| x.dipped_joint_spacing_m).collect(),
        )
        .f("weight_km", c.iter().map(|x| x.weight_km).collect())
        .f("simulated_s", c.iter().map(|x| x.simulated_s).collect())
        .f(
            "max_damage_per_km",
            c.iter().map(|x| x.max_damage_per_km).collect(),
        )
        .of("min_normal_force_n", wheel(c, |w| w.min_normal_force_n))
        .of("max_normal_force_n", wheel(c, |w| w.max_normal_force_n))
        .of("max_unloading_ratio", wheel(c, |w| w.max_unloading_ratio))
        .of("max_contact_loss_pct", wheel(c, |w| w.max_contact_loss_pct))
}

/// A wheel–rail column of the conditions table (null for reports without wheel data).
fn wheel(c: &[ConditionInfo], f: impl Fn(&WheelRailInfo) -> f64) -> Vec<Option<f64>> {
    c.iter().map(|x| x.wheel_rail.as_ref().map(&f)).collect()
}

/// Per-bearing life table: one row per bearing.
pub fn bearings(r: &Report) -> Table {
    let b = &r.bearings;
    let col = |f: fn(&super::BearingReport) -> f64| b.iter().map(f).collect::<Vec<f64>>();
    Table::default()
        .s("bearing", b.iter().map(|x| x.id.clone()).collect())
        .f("l10_km", col(|x| x.l10_km))
        .f("l10_years", col(|x| x.l10_years))
        .f("lnm_km", col(|x| x.lnm_km))
        .f("a_iso", col(|x| x.a_iso))
        .f("l10_iso281_km", col(|x| x.l10_iso281_km))
        .f("l10_rainflow_km", col(|x| x.l10_rainflow_km))
        .f("p_eq_n", col(|x| x.p_eq_n))
        .f(
            "peak_outer_contact_load_n",
            col(|x| x.peak_outer_contact_load_n),
        )
        .f(
            "peak_contact_stress_mpa",
            col(|x| x.peak_contact_stress_mpa),
        )
        .f("static_safety_s0", col(|x| x.static_safety_s0))
        .f(
            "half_window_spread_pct",
            col(|x| x.convergence.half_window_spread_pct),
        )
}

/// Per-row life table: one row per bearing and raceway row.
pub fn rows(r: &Report) -> Table {
    let (mut id, mut row, mut l10, mut l10y, mut peak, mut stress) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    for b in &r.bearings {
        for rr in &b.rows {
            id.push(b.id.clone());
            row.push(rr.row as u64);
            l10.push(rr.l10_km);
            l10y.push(rr.l10_km / r.route.annual_km);
            peak.push(rr.peak_outer_contact_load_n);
            stress.push(rr.peak_contact_stress_mpa);
        }
    }
    Table::default()
        .s("bearing", id)
        .u("row", row)
        .f("l10_km", l10)
        .f("l10_years", l10y)
        .f("peak_outer_contact_load_n", peak)
        .f("peak_contact_stress_mpa", stress)
}

/// Exceedance table: bearing, row, level, cycles.
pub fn exceedance(r: &Report) -> Table {
    let (mut id, mut row, mut lvl, mut per, mut life, mut basis) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    for b in &r.bearings {
        for rr in &b.rows {
            for p in &rr.exceedance {
                id.push(b.id.clone());
                row.push(rr.row as u64);
                lvl.push(p.level_n);
                per.push(p.cycles_per_1000_km);
                life.push(p.cycles_design_life);
                basis.push(p.basis.clone());
            }
        }
    }
    Table::default()
        .s("bearing", id)
        .u("row", row)
        .f("level_n", lvl)
        .f("cycles_per_1000_km", per)
        .f("cycles_design_life", life)
        .s("basis", basis)
}

/// The four tables by file stem, each with the report's metadata, as [`write_all`] writes them.
pub fn all(r: &Report) -> [(&'static str, Table); 4] {
    let meta = |t: Table| {
        t.report_meta(
            &r.tool.version,
            r.tool.model_revision,
            &r.input_digest,
            &r.route.name,
        )
    };
    [
        ("conditions", meta(conditions(r))),
        ("bearings", meta(bearings(r))),
        ("rows", meta(rows(r))),
        ("exceedance", meta(exceedance(r))),
    ]
}

/// Write the four tables into `dir`, each with the report's metadata.
pub fn write_all(r: &Report, dir: &Path) -> crate::Result<()> {
    for (stem, t) in all(r) {
        t.write(dir, stem)?;
    }
    Ok(())
}
