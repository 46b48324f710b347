//! Reprofiling-interval sweeps (`axlelife plan`, and `axlelife conditions --intervals-km`).
//!
//! An interval changes only the polygon quadrature ([`super::expand::cycle_weights`]): the
//! polygon states sit on the route's common mileage grid (`polygon_grid_km`), which does not
//! depend on the interval, so the expansions of a sweep share their conditions and a condition
//! simulated for one interval is a cache hit for every other interval that needs it.

use super::expand::{expand, Expansion};
use super::RouteInputs;
use crate::error::{Error, InputError};

/// Largest reprofiling interval a route may ask for, km (as the route file's own check).
pub const MAX_INTERVAL_KM: f64 = 2e6;
/// Largest number of intervals in one sweep.
pub const MAX_INTERVALS: usize = 1000;

/// The route's inputs with another reprofiling interval (everything else unchanged).
/// Measured wheels are grown with the growth law over each interval (the interval is then the
/// km from the measurement until reprofiling).
pub fn with_interval(inputs: &RouteInputs, interval_km: f64) -> RouteInputs {
    let mut i = inputs.clone();
    i.route.value.wheels.reprofiling_interval_km = interval_km;
    if let Some(m) = i.measured_wheels.as_mut() {
        m.grow = true;
    }
    i
}

/// One interval of a sweep with its expansion.
#[derive(Debug, Clone)]
pub struct SweepPoint {
    pub interval_km: f64,
    pub inputs: RouteInputs,
    pub expansion: Expansion,
}

/// A sweep: the expansions of every interval and the union of their conditions (sorted by id,
/// each once).
#[derive(Debug, Clone)]
pub struct Sweep {
    pub points: Vec<SweepPoint>,
    pub conditions: Vec<super::condition::Condition>,
    pub ids: Vec<String>,
}

/// Expand the route at every interval and collect the distinct conditions.
pub fn expand_sweep(inputs: &RouteInputs, intervals_km: &[f64]) -> Result<Sweep, Error> {
    let mut points = Vec::with_capacity(intervals_km.len());
    let mut all: std::collections::BTreeMap<String, super::condition::Condition> =
        Default::default();
    for &interval_km in intervals_km {
        let inputs = with_interval(inputs, interval_km);
        let expansion = expand(&inputs)?;
        for (c, id) in expansion.conditions.iter().zip(&expansion.ids) {
            all.entry(id.clone()).or_insert_with(|| c.clone());
        }
        points.push(SweepPoint {
            interval_km,
            inputs,
            expansion,
        });
    }
    let (ids, conditions) = all.into_iter().unzip();
    Ok(Sweep {
        points,
        conditions,
        ids,
    })
}

/// Parse `--intervals-km`: `START..END:STEP` (inclusive of END when on the step) or a comma list
/// `50000,100000,150000`. Intervals come back sorted ascending, distinct, each in
/// (0, 2e6] km.
pub fn parse_intervals(text: &str, flag: &str) -> Result<Vec<f64>, Error> {
    let bad = |why: String| {
        Error::Input(vec![InputError::new(format!(
            "{flag} {text:?}: {why}; allowed: START..END:STEP (e.g. 50000..300000:25000) or a \
             comma-separated list, every interval in (0, {MAX_INTERVAL_KM:e}] km"
        ))])
    };
    let num = |s: &str| -> Result<f64, Error> {
        let s = s.trim().replace('_', "");
        s.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(format!("{s:?} is not a finite number")))
    };
    let mut v: Vec<f64> = if let Some((range, step)) = text.split_once(':') {
        let (a, b) = range
            .split_once("..")
            .ok_or_else(|| bad("a range needs START..END".into()))?;
        let (a, b, step) = (num(a)?, num(b)?, num(step)?);
        if step <= 0.0 {
            return Err(bad(format!("the step {step} must be > 0")));
        }
        if b < a {
            return Err(bad(format!("END {b} is below START {a}")));
        }
        let n = ((b - a) / step + 1e-9).floor() as usize + 1;
        if n > MAX_INTERVALS {
            return Err(bad(format!("{n} intervals (at most {MAX_INTERVALS})")));
        }
        (0..n).map(|k| a + k as f64 * step).collect()
    } else {
        text.split(',').map(num).collect::<Result<_, _>>()?
    };
    if v.is_empty() {
        return Err(bad("no interval".into()));
    }
    if let Some(x) = v.iter().find(|x| !(**x > 0.0 && **x <= MAX_INTERVAL_KM)) {
        return Err(bad(format!("{x} km is out of range")));
    }
    v.sort_by(f64::total_cmp);
    v.dedup();
    if v.len() > MAX_INTERVALS {
        return Err(bad(format!(
            "{} intervals (at most {MAX_INTERVALS})",
            v.len()
        )));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_and_list_parse() {
        let v = parse_intervals("50000..300000:25000", "--intervals-km").unwrap();
        assert_eq!(v.len(), 11);
        assert_eq!(v[0], 50000.0);
        assert_eq!(v[10], 300000.0);
        let v = parse_intervals("150000, 50000,100000,50000", "--intervals-km").unwrap();
        assert_eq!(v, vec![50000.0, 100000.0, 150000.0]);
        // END not on the step: stops before it.
        let v = parse_intervals("10..35:10", "--intervals-km").unwrap();
        assert_eq!(v, vec![10.0, 20.0, 30.0]);
    }

    #[test]
    fn bad_ranges_are_errors_naming_the_flag() {
        for t in [
            "", "a..b:1", "10..5:1", "0..10:5", "1..10:0", "1..10:-1", "1..1e9:1", "nan", "5,inf",
            "-5",
        ] {
            let e = parse_intervals(t, "--intervals-km")
                .unwrap_err()
                .to_string();
            assert!(e.contains("--intervals-km"), "{t}: {e}");
        }
    }
}
