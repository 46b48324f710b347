//! A route with some of its inputs set to other values (`axlelife uncertainty`): a dotted field
//! path of the route or of its vehicle, bearing or track set to a number, or a derived knob
//! that scales a table. The changed specs are validated as the files are; conditions embed the
//! vehicle, bearing and track, so a changed input changes the condition ids and the cache never
//! mixes them.

use super::RouteInputs;
use crate::config::uncertainty::UncertainInput;
use crate::config::Validate;
use crate::error::Error;
use serde::{de::DeserializeOwned, Serialize};

/// Derived knob: multiplies every polygon amplitude of the growth table.
pub const POLYGON_SCALE: &str = "wheels.polygon_scale";
/// Derived knob: multiplies every segment's irregularity scale.
pub const IRREGULARITY_SCALE: &str = "segments[*].irregularity.scale";

/// The route's inputs with `values[k]` at `inputs[k].path`: every value set first, then each
/// changed component validated once, so that fields checked against each other (ν100 below
/// ν40, low below high) see all their new values together.
pub fn with_values(
    base: &RouteInputs,
    inputs: &[UncertainInput],
    values: &[f64],
) -> Result<RouteInputs, String> {
    let mut r = base.clone();
    let mut changed = [false; 4];
    for (u, &x) in inputs.iter().zip(values) {
        let k = set(&mut r, &u.path, x)
            .map_err(|e| format!("{} = {}: {e}", u.path, crate::render::num_exact(x)))?;
        changed[k] = true;
    }
    let named = |what: &str, e: String| format!("the {what} with these values: {e}");
    if changed[0] {
        validated(&r.route.value).map_err(|e| named("route", e))?;
    }
    if changed[1] {
        validated(&r.vehicle.value).map_err(|e| named("vehicle", e))?;
    }
    if changed[2] {
        validated(&r.bearing.value).map_err(|e| named("bearing", e))?;
    }
    if changed[3] {
        validated(&r.track.value).map_err(|e| named("track", e))?;
    }
    Ok(r)
}

/// The route at every sample of `values` ([`with_values`]); a sample whose values together are
/// not a valid route is an error located at the route's `uncertainty.inputs`.
pub fn samples(
    base: &RouteInputs,
    inputs: &[UncertainInput],
    values: &[Vec<f64>],
) -> Result<Vec<RouteInputs>, Error> {
    values
        .iter()
        .enumerate()
        .map(|(i, v)| {
            with_values(base, inputs, v).map_err(|e| {
                crate::config::field_error(
                    &base.route,
                    "uncertainty.inputs",
                    format!("sample {}", i + 1),
                    format!("the inputs' values together are not a valid route: {e}"),
                )
            })
        })
        .collect()
}

/// Set `path` to `x`; returns which component changed (route, vehicle, bearing, track).
fn set(r: &mut RouteInputs, path: &str, x: f64) -> Result<usize, String> {
    match path {
        POLYGON_SCALE => {
            for o in &mut r.route.value.wheels.polygon {
                o.amplitude_mm.iter_mut().for_each(|a| *a *= x);
            }
            Ok(0)
        }
        IRREGULARITY_SCALE => {
            for s in &mut r.route.value.segments {
                s.irregularity.scale *= x;
            }
            Ok(0)
        }
        _ => {
            if let Some(rest) = path.strip_prefix("vehicle.") {
                set_field(&mut r.vehicle.value, rest, x).map(|_| 1)
            } else if let Some(rest) = path.strip_prefix("bearing.") {
                set_field(&mut r.bearing.value, rest, x).map(|_| 2)
            } else if let Some(rest) = path.strip_prefix("track.") {
                set_field(&mut r.track.value, rest, x).map(|_| 3)
            } else {
                set_field(&mut r.route.value, path, x).map(|_| 0)
            }
        }
    }
}

fn validated<T: Validate>(spec: &T) -> Result<(), String> {
    let mut v = crate::config::Validator::for_cli();
    spec.validate(&mut v);
    v.finish().map_err(|e| e.to_string())
}

/// Set the number at dotted `path` (`a.b[2].c`) of `spec` (validated by the caller).
fn set_field<T: Serialize + DeserializeOwned>(
    spec: &mut T,
    path: &str,
    x: f64,
) -> Result<(), String> {
    let mut v = serde_json::to_value(&*spec).map_err(|e| e.to_string())?;
    let mut at = &mut v;
    for part in path.split('.') {
        let (name, index) = match part.split_once('[') {
            Some((n, i)) => {
                let i: usize = i
                    .strip_suffix(']')
                    .and_then(|i| i.parse().ok())
                    .ok_or_else(|| format!("`{part}` is not `name[index]`"))?;
                (n, Some(i))
            }
            None => (part, None),
        };
        at = at.get_mut(name).ok_or_else(|| {
            format!("no field `{name}` here (the file's fields are its schema's)")
        })?;
        if let Some(i) = index {
            let len = at.as_array().map_or(0, Vec::len);
            at = at
                .get_mut(i)
                .ok_or_else(|| format!("`{name}` has {len} entries, no [{i}]"))?;
        }
    }
    if !at.is_number() {
        return Err(format!(
            "is {} in the file, not a number (only numbers can be uncertain)",
            if at.is_null() {
                "not given"
            } else {
                "not a number"
            }
        ));
    }
    *at = serde_json::Number::from_f64(x)
        .map(serde_json::Value::Number)
        .ok_or("is not finite")?;
    *spec = serde_json::from_value(v).map_err(|e| format!("does not fit the field: {e}"))?;
    Ok(())
}

/// Check every input's path and its extremes on the route before any simulation: a located
/// error at the input's line for an unknown path or a value the field does not allow.
pub fn check(base: &RouteInputs) -> Result<(), Error> {
    let Some(spec) = &base.route.value.uncertainty else {
        return Ok(());
    };
    let mut errors = Vec::new();
    for (i, u) in spec.inputs.iter().enumerate() {
        for x in u.extremes() {
            if let Err(e) = with_values(base, std::slice::from_ref(u), &[x]) {
                let field = format!("uncertainty.inputs[{i}].path");
                if let Error::Input(mut v) =
                    crate::config::field_error(&base.route, &field, &u.path, e)
                {
                    errors.append(&mut v);
                }
                break;
            }
        }
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(Error::Input(errors))
    }
}
