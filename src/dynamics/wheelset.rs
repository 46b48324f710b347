//! A single wheelset with a sprung mass on its primary suspension, rolling over the flexible
//! track: the subsystem that validates track, contact and integrator before the full vehicle.
//!
//! Degrees of freedom (upwards and left-side-up roll positive, from the unloaded state):
//! left rail (modal + supports), right rail (same), wheelset bounce z_w and roll θ_w, sprung-mass
//! bounce z_s and roll θ_s. Left wheel height z_w + b θ_w, right z_w − b θ_w (b = half the
//! contact spacing); the primary springs act at ± half the primary lateral span.

use super::contact::{hertz_force, hertz_potential};
use super::excitation_input::{RailProfile, WheelProfile};
use super::integrator::{CarriedState, Dynamics};
use super::track::VerticalTrack;
use super::window::{WindowPolicy, WindowShift};
use crate::bearing::geometry::G as GRAVITY;

/// Parameters of the wheelset subsystem, SI units.
#[derive(Debug, Clone)]
pub struct WheelsetParams {
    pub wheelset_mass: f64,
    pub wheelset_roll_inertia: f64,
    pub sprung_mass: f64,
    pub sprung_roll_inertia: f64,
    /// Primary suspension per side.
    pub primary_k: f64,
    pub primary_c: f64,
    /// Half the lateral span of the primary springs, m.
    pub primary_half_span: f64,
    /// Half the lateral distance between the contact points, m.
    pub contact_half_span: f64,
    pub wheel_radius: f64,
    /// Hertz constant G of p = (δ/G)^(3/2), m/N^(2/3).
    pub hertz_g: f64,
    pub speed: f64,
    /// Wheelset position in window coordinates at t = 0, m.
    pub x_start: f64,
    /// Window coordinate → route coordinate offset (route x = window x + offset).
    pub route_offset: f64,
}

/// State indices of the wheelset's own degrees of freedom.
#[derive(Debug, Clone, Copy)]
pub struct WheelsetDofs {
    pub zw: usize,
    pub tw: usize,
    pub zs: usize,
    pub ts: usize,
}

pub struct WheelsetOnTrack {
    pub track: VerticalTrack,
    pub p: WheelsetParams,
    pub rail: Box<dyn RailProfile>,
    pub wheel: Box<dyn WheelProfile>,
    pub dofs: WheelsetDofs,
    rail_dofs: usize,
    mass: Vec<f64>,
    /// Scratch: mode shapes at the contact point.
    phi: Vec<f64>,
    /// Last evaluated contact forces [left, right], N, and compressions, m.
    pub contact_force: [f64; 2],
    pub compression: [f64; 2],
    /// Moving track window for long runs (None: the track is long enough as it is).
    pub window: Option<(WindowPolicy, WindowShift)>,
    /// Number of window moves so far.
    pub window_moves: u64,
}

impl WheelsetOnTrack {
    pub fn new(
        track: VerticalTrack,
        p: WheelsetParams,
        rail: Box<dyn RailProfile>,
        wheel: Box<dyn WheelProfile>,
    ) -> Self {
        let rail_dofs = track.dofs();
        let base = 2 * rail_dofs;
        let dofs = WheelsetDofs {
            zw: base,
            tw: base + 1,
            zs: base + 2,
            ts: base + 3,
        };
        let mut mass = track.masses();
        mass.extend(track.masses());
        mass.extend([
            p.wheelset_mass,
            p.wheelset_roll_inertia,
            p.sprung_mass,
            p.sprung_roll_inertia,
        ]);
        let phi = vec![0.0; track.modes()];
        WheelsetOnTrack {
            track,
            p,
            rail,
            wheel,
            dofs,
            rail_dofs,
            mass,
            phi,
            contact_force: [0.0; 2],
            compression: [0.0; 2],
            window: None,
            window_moves: 0,
        }
    }

    /// Let the track window follow the wheelset: moves keep the wheel `policy.back_margin` from
    /// the window's start once it comes within `policy.front_margin` of its end.
    pub fn with_moving_window(mut self, policy: WindowPolicy) -> Self {
        let room = self.track.length() - policy.front_margin - policy.back_margin;
        let n = ((room / self.track.spacing).floor() as usize).max(1);
        self.window = Some((policy, WindowShift::new(&self.track, n)));
        self
    }

    /// Wheelset position in window coordinates at time t.
    pub fn position(&self, t: f64) -> f64 {
        self.p.x_start + self.p.speed * t
    }

    /// Wheel rotation angle at time t (rolling without slip), rad.
    pub fn wheel_angle(&self, t: f64) -> f64 {
        self.p.speed * t / self.p.wheel_radius
    }

    /// Rail displacement (m) of rail `r` at window position `x` from the state.
    pub fn rail_displacement(&self, x_state: &[f64], r: usize, x: f64) -> f64 {
        let mut phi = vec![0.0; self.track.modes()];
        self.track.beam.shapes(x, &mut phi);
        let q = &x_state[r * self.rail_dofs..r * self.rail_dofs + self.track.modes()];
        phi.iter().zip(q).map(|(a, b)| a * b).sum()
    }

    /// Total mechanical energy (kinetic + elastic + Hertz + gravity), J, for the energy check.
    pub fn energy(&self, x: &[f64], v: &[f64], t: f64) -> f64 {
        let kin: f64 = self.mass.iter().zip(v).map(|(m, v)| 0.5 * m * v * v).sum();
        let rd = self.rail_dofs;
        let mut pot =
            self.track.potential_energy(&x[..rd]) + self.track.potential_energy(&x[rd..2 * rd]);
        let d = self.dofs;
        let (bp, b) = (self.p.primary_half_span, self.p.contact_half_span);
        for s in [1.0, -1.0] {
            let e = (x[d.zs] + s * bp * x[d.ts]) - (x[d.zw] + s * bp * x[d.tw]);
            pot += 0.5 * self.p.primary_k * e * e;
        }
        pot += GRAVITY * (self.p.wheelset_mass * x[d.zw] + self.p.sprung_mass * x[d.zs]);
        let xw = self.position(t);
        for (r, s) in [(0usize, 1.0), (1, -1.0)] {
            let delta = self.rail_displacement(x, r, xw) - (x[d.zw] + s * b * x[d.tw]);
            pot += hertz_potential(delta, self.p.hertz_g);
        }
        kin + pot
    }
}

impl Dynamics for WheelsetOnTrack {
    fn dofs(&self) -> usize {
        self.mass.len()
    }

    fn health_channel_names(&self) -> Vec<String> {
        WHEELSET_CHANNELS[..2]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    fn health_channel_values(&self, out: &mut [f64]) {
        out[..2].copy_from_slice(&self.contact_force);
    }

    fn mass(&self) -> &[f64] {
        &self.mass
    }

    fn forces(&mut self, t: f64, x: &[f64], v: &[f64], f: &mut [f64]) {
        let rd = self.rail_dofs;
        let n = self.track.modes();
        // Track (both rails).
        self.track.forces(&x[..rd], &v[..rd], &mut f[..rd]);
        self.track
            .forces(&x[rd..2 * rd], &v[rd..2 * rd], &mut f[rd..2 * rd]);
        let d = self.dofs;
        let (bp, b) = (self.p.primary_half_span, self.p.contact_half_span);
        let (kp, cp) = (self.p.primary_k, self.p.primary_c);
        let (mut fzw, mut ftw, mut fzs, mut fts) = (
            -self.p.wheelset_mass * GRAVITY,
            0.0,
            -self.p.sprung_mass * GRAVITY,
            0.0,
        );
        // Primary suspension, one per side.
        for s in [1.0, -1.0] {
            let e = (x[d.zs] + s * bp * x[d.ts]) - (x[d.zw] + s * bp * x[d.tw]);
            let ed = (v[d.zs] + s * bp * v[d.ts]) - (v[d.zw] + s * bp * v[d.tw]);
            let fsp = kp * e + cp * ed; // tension positive: pulls the sprung mass down
            fzs -= fsp;
            fts -= s * bp * fsp;
            fzw += fsp;
            ftw += s * bp * fsp;
        }
        // Wheel–rail contact at the current wheel position.
        let xw = self.position(t);
        let xr = xw + self.p.route_offset;
        let beta = self.wheel_angle(t);
        self.track.beam.shapes(xw, &mut self.phi);
        for (r, s) in [(0usize, 1.0), (1, -1.0)] {
            let q = &x[r * rd..r * rd + n];
            let w_rail: f64 = self.phi.iter().zip(q).map(|(a, b)| a * b).sum();
            let wheel = x[d.zw] + s * b * x[d.tw];
            let delta =
                w_rail + self.rail.height(r, xr) - wheel - self.wheel.radius_deviation(r, beta);
            let pforce = hertz_force(delta, self.p.hertz_g);
            self.contact_force[r] = pforce;
            self.compression[r] = delta;
            fzw += pforce;
            ftw += s * b * pforce;
            for (fk, pk) in f[r * rd..r * rd + n].iter_mut().zip(&self.phi) {
                *fk -= pforce * pk;
            }
        }
        f[d.zw] = fzw;
        f[d.tw] = ftw;
        f[d.zs] = fzs;
        f[d.ts] = fts;
    }

    fn after_step(&mut self, t: f64, mut state: CarriedState<'_>) {
        let Some((policy, shift)) = self.window.as_mut() else {
            return;
        };
        let xw = self.p.x_start + self.p.speed * t;
        if xw < self.track.length() - policy.front_margin {
            return;
        }
        let rd = self.rail_dofs;
        for vec in state.all() {
            for r in 0..2 {
                shift.apply(&self.track, &mut vec[r * rd..(r + 1) * rd]);
            }
        }
        self.p.x_start -= shift.distance;
        self.p.route_offset += shift.distance;
        self.window_moves += 1;
    }

    fn dof_name(&self, i: usize) -> String {
        let rd = self.rail_dofs;
        let n = self.track.modes();
        let d = self.dofs;
        if i < 2 * rd {
            let rail = if i < rd { "left" } else { "right" };
            let j = i % rd;
            if j < n {
                format!("{rail} rail vertical mode {}", j + 1)
            } else {
                let m = self.track.chain_masses.len().max(1);
                format!(
                    "{rail} rail support chain sine coordinate {} level {}",
                    (j - n) / m + 1,
                    (j - n) % m
                )
            }
        } else if i == d.zw {
            "wheelset bounce".into()
        } else if i == d.tw {
            "wheelset roll".into()
        } else if i == d.zs {
            "sprung mass bounce".into()
        } else {
            "sprung mass roll".into()
        }
    }
}

impl WheelsetParams {
    /// Parameters from a vehicle file: the sprung mass is what one wheelset carries of the car
    /// body and its bogie frame (car body/4 + bogie frame/2), with the matching share of their
    /// roll inertias; the primary suspension is one axle box's per side.
    pub fn from_vehicle(v: &crate::config::VehicleSpec, speed: f64, x_start: f64) -> Self {
        let r = v.wheelset.wheel_diameter_m / 2.0;
        WheelsetParams {
            wheelset_mass: v.wheelset.mass_kg,
            wheelset_roll_inertia: v.wheelset.inertia_kg_m2.roll,
            sprung_mass: v.car_body.mass_kg / 4.0 + v.bogie_frame.mass_kg / 2.0,
            sprung_roll_inertia: v.car_body.inertia_kg_m2.roll / 4.0
                + v.bogie_frame.inertia_kg_m2.roll / 2.0,
            primary_k: v.primary_suspension.stiffness_n_per_m.vertical,
            primary_c: v.primary_suspension.damping_n_s_per_m.vertical,
            primary_half_span: v.geometry.primary_lateral_span_m / 2.0,
            contact_half_span: v.wheel_rail.contact_spacing_m / 2.0,
            wheel_radius: r,
            hertz_g: v
                .wheel_rail
                .hertz_constant_m_per_n_2_3
                .unwrap_or_else(|| super::contact::hertz_constant_worn(r)),
            speed,
            x_start,
            route_offset: 0.0,
        }
    }

    /// Static wheel load per wheel, N.
    pub fn static_wheel_load(&self) -> f64 {
        (self.wheelset_mass + self.sprung_mass) * GRAVITY / 2.0
    }
}

impl WheelsetOnTrack {
    /// Initial guess for the static solve: the wheelset lowered by its Hertz compression and the
    /// sprung mass further by the primary springs' static deflection (rail deflection left to
    /// Newton).
    pub fn initial_guess(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.mass.len()];
        let p0 = self.p.static_wheel_load();
        let d = self.dofs;
        x[d.zw] = -super::contact::hertz_compression(p0, self.p.hertz_g);
        x[d.zs] = x[d.zw] - self.p.sprung_mass * GRAVITY / (2.0 * self.p.primary_k);
        x
    }
}

/// Output channels of the wheelset model, in [`Observable::channel_values`] order.
///
/// [`Observable::channel_values`]: super::observers::Observable::channel_values
pub const WHEELSET_CHANNELS: [&str; 8] = [
    "wheel_rail_force_left_n",
    "wheel_rail_force_right_n",
    "wheelset_displacement_m",
    "wheelset_acceleration_m_s2",
    "sprung_displacement_m",
    "rail_displacement_left_m",
    "rail_displacement_right_m",
    "wheelset_position_m",
];

impl super::observers::Observable for WheelsetOnTrack {
    fn channel_names(&self) -> Vec<String> {
        WHEELSET_CHANNELS.iter().map(|s| s.to_string()).collect()
    }

    fn channel_values(&self, t: f64, x: &[f64], _v: &[f64], a: &[f64], out: &mut [f64]) {
        let d = self.dofs;
        let rd = self.rail_dofs;
        let n = self.track.modes();
        // The contact forces were evaluated at this state by the last force call; the rail
        // displacement under the wheel is recomputed from the shapes cached there.
        let rail = |r: usize| -> f64 {
            self.phi
                .iter()
                .zip(&x[r * rd..r * rd + n])
                .map(|(p, q)| p * q)
                .sum()
        };
        out[0] = self.contact_force[0];
        out[1] = self.contact_force[1];
        out[2] = x[d.zw];
        out[3] = a[d.zw];
        out[4] = x[d.zs];
        out[5] = rail(0);
        out[6] = rail(1);
        out[7] = self.position(t) + self.p.route_offset;
    }
}
