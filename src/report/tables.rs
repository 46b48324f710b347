//! Tables of a report as CSV and Parquet (polars): conditions, per-bearing life, exceedance.
//!
//! CSV is written by hand (shortest round-trip floats, `,` separated, header line), Parquet with
//! polars; both atomically.

use super::{ConditionInfo, Report, WheelRailInfo};
use crate::report_io::write_atomic;
use crate::Error;
use std::path::Path;

/// One column of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Col {
    F64(Vec<f64>),
    U64(Vec<u64>),
    Str(Vec<String>),
}

/// A named-column table.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    pub columns: Vec<(String, Col)>,
}

impl Table {
    pub fn f(mut self, name: &str, v: Vec<f64>) -> Self {
        self.columns.push((name.into(), Col::F64(v)));
        self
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
            Col::U64(v) => v.len(),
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
                    Col::U64(v) => out.push_str(&v[i].to_string()),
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
                Col::U64(v) => Column::new(n.as_str().into(), v.clone()),
                Col::Str(v) => Column::new(n.as_str().into(), v.clone()),
            })
            .collect();
        let mut df = DataFrame::new_infer_height(cols).map_err(|e| Error::Other(e.to_string()))?;
        let mut buf = Vec::new();
        ParquetWriter::new(&mut buf)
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
        .f("speed_kmh", c.iter().map(|x| x.speed_kmh).collect())
        .f("payload_kg", c.iter().map(|x| x.payload_kg).collect())
        .f(
            "curve_radius_m",
            c.iter()
                .map(|x| x.curve_radius_m.unwrap_or(f64::NAN))
                .collect(),
        )
        .f(
            "dipped_joint_spacing_m",
            c.iter()
                .map(|x| x.dipped_joint_spacing_m.unwrap_or(f64::NAN))
                .collect(),
        )
        .f("weight_km", c.iter().map(|x| x.weight_km).collect())
        .f("simulated_s", c.iter().map(|x| x.simulated_s).collect())
        .f(
            "max_damage_per_km",
            c.iter().map(|x| x.max_damage_per_km).collect(),
        )
        .f("min_normal_force_n", wheel(c, |w| w.min_normal_force_n))
        .f("max_normal_force_n", wheel(c, |w| w.max_normal_force_n))
        .f("max_unloading_ratio", wheel(c, |w| w.max_unloading_ratio))
        .f("max_contact_loss_pct", wheel(c, |w| w.max_contact_loss_pct))
}

/// A wheel–rail column of the conditions table (NaN for reports without wheel data).
fn wheel(c: &[ConditionInfo], f: impl Fn(&WheelRailInfo) -> f64) -> Vec<f64> {
    c.iter()
        .map(|x| x.wheel_rail.as_ref().map_or(f64::NAN, &f))
        .collect()
}

/// Per-bearing (and per-row) life table: one row per bearing and row (row 0 = whole bearing).
pub fn bearings(r: &Report) -> Table {
    let mut id = Vec::new();
    let mut row = Vec::new();
    let mut l10 = Vec::new();
    let mut l10y = Vec::new();
    let mut lnm = Vec::new();
    let mut iso = Vec::new();
    let mut rf = Vec::new();
    let mut peq = Vec::new();
    let mut peak = Vec::new();
    let mut stress = Vec::new();
    let mut s0 = Vec::new();
    for b in &r.bearings {
        id.push(b.id.clone());
        row.push(0);
        l10.push(b.l10_km);
        l10y.push(b.l10_years);
        lnm.push(b.lnm_km);
        iso.push(b.l10_iso281_km);
        rf.push(b.l10_rainflow_km);
        peq.push(b.p_eq_n);
        peak.push(b.peak_outer_contact_load_n);
        stress.push(b.peak_contact_stress_mpa);
        s0.push(b.static_safety_s0);
        for rr in &b.rows {
            id.push(b.id.clone());
            row.push(rr.row as u64);
            l10.push(rr.l10_km);
            l10y.push(rr.l10_km / r.route.annual_km);
            lnm.push(f64::NAN);
            iso.push(f64::NAN);
            rf.push(f64::NAN);
            peq.push(f64::NAN);
            peak.push(rr.peak_outer_contact_load_n);
            stress.push(rr.peak_contact_stress_mpa);
            s0.push(f64::NAN);
        }
    }
    Table::default()
        .s("bearing", id)
        .u("row", row)
        .f("l10_km", l10)
        .f("l10_years", l10y)
        .f("lnm_km", lnm)
        .f("l10_iso281_km", iso)
        .f("l10_rainflow_km", rf)
        .f("p_eq_n", peq)
        .f("peak_outer_contact_load_n", peak)
        .f("peak_contact_stress_mpa", stress)
        .f("static_safety_s0", s0)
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

/// Write the three tables into `dir`.
pub fn write_all(r: &Report, dir: &Path) -> crate::Result<()> {
    conditions(r).write(dir, "conditions")?;
    bearings(r).write(dir, "bearings")?;
    exceedance(r).write(dir, "exceedance")
}
