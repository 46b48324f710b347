//! What the dynamics needs from the excitation library, as two small traits: the vertical rail
//! profile seen by each wheel and each wheel's radius deviation. Implemented by the excitation
//! library's types; the smooth versions here are the "no excitation" case.

/// Rail geometry (irregularity plus local defects) along the route.
pub trait RailProfile: Send + Sync {
    /// Height of rail `rail` (0 left, 1 right) at route position `x` (m), upwards positive, m.
    fn height(&self, rail: usize, x: f64) -> f64;
    /// Lateral position of the head of rail `rail` at route position `x`, vehicle frame
    /// (positive towards the left rail), m.
    fn lateral(&self, rail: usize, x: f64) -> f64;
}

/// Out-of-roundness of the wheels of one wheelset.
pub trait WheelProfile: Send + Sync {
    /// Radius deviation Δr (m) of wheel `wheel` (0 left, 1 right) at rotation angle `beta`;
    /// the rolling radius is R − Δr (paper eq. 14).
    fn radius_deviation(&self, wheel: usize, beta: f64) -> f64;
}

/// Perfect rail.
pub struct SmoothRail;
impl RailProfile for SmoothRail {
    fn height(&self, _rail: usize, _x: f64) -> f64 {
        0.0
    }
    fn lateral(&self, _rail: usize, _x: f64) -> f64 {
        0.0
    }
}

/// Perfectly round wheels.
pub struct RoundWheel;
impl WheelProfile for RoundWheel {
    fn radius_deviation(&self, _wheel: usize, _beta: f64) -> f64 {
        0.0
    }
}

use crate::excitation::defects::TrackDefects;
use crate::excitation::polygon::WheelPolygon;
use crate::excitation::profile::RailIrregularity;
use std::sync::Arc;

/// The same polygon on both wheels of a wheelset (the paper's "no phase difference between the
/// two wheels").
impl WheelProfile for WheelPolygon {
    #[inline]
    fn radius_deviation(&self, _wheel: usize, beta: f64) -> f64 {
        WheelPolygon::radius_deviation(self, beta)
    }
}

/// What a rail offers the wheels: irregularity (optional) plus local defects. Both use the
/// excitation library's vertical convention, positive = rail surface lower (Zhai's z-down), so the
/// rail-top height seen by the dynamics (upwards positive) is their negative sum.
#[derive(Debug, Clone, Default)]
pub struct RailInput {
    /// Shared: conditions on the same track sample hold one copy (`route::rail_samples`).
    pub irregularity: Option<Arc<RailIrregularity>>,
    /// Short-wave rail roughness (vertical, per rail), on its own finer grid.
    pub roughness: Option<Arc<RailIrregularity>>,
    pub defects: TrackDefects,
}

impl RailProfile for RailInput {
    #[inline]
    fn height(&self, rail: usize, x: f64) -> f64 {
        let (dl, dr) = self.defects.vertical_at(x);
        let mut down = if rail == 0 { dl } else { dr };
        for irr in [&self.irregularity, &self.roughness].into_iter().flatten() {
            let p = irr.at(x);
            down += if rail == 0 { p.left_z_m } else { p.right_z_m };
        }
        -down
    }

    /// The excitation library's lateral irregularity is positive towards the right rail; the
    /// vehicle frame's y is positive towards the left. Local defects are vertical only.
    #[inline]
    fn lateral(&self, rail: usize, x: f64) -> f64 {
        match &self.irregularity {
            Some(irr) => {
                let p = irr.at(x);
                -(if rail == 0 { p.left_y_m } else { p.right_y_m })
            }
            None => 0.0,
        }
    }
}

/// Perfectly round wheels for `n` wheelsets.
pub fn round_wheels(n: usize) -> Vec<Box<dyn WheelProfile>> {
    (0..n)
        .map(|_| Box::new(RoundWheel) as Box<dyn WheelProfile>)
        .collect()
}

/// A polygon on one wheel of a wheelset only (0 left, 1 right); the other wheel is round.
pub struct OneWheel {
    pub polygon: WheelPolygon,
    pub wheel: usize,
}

impl WheelProfile for OneWheel {
    #[inline]
    fn radius_deviation(&self, wheel: usize, beta: f64) -> f64 {
        if wheel == self.wheel {
            self.polygon.radius_deviation(beta)
        } else {
            0.0
        }
    }
}
