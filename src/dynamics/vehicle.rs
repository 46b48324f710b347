//! The vehicle's rigid bodies and suspensions, assembled from a vehicle file: car body, two
//! bogie frames, four wheelsets and eight axle boxes, with the primary suspension (axle box ↔
//! bogie frame), the secondary suspension (bogie frame ↔ car body), yaw dampers and anti-roll
//! bars. The wheelset ↔ axle-box link is the bearing and the wheelset ↔ rail link is the contact;
//! both are added by the coupled model, not here.
//!
//! Coordinates (see [`super::bodies`]): x forward, y left, z up. Reference points: each body's
//! centre of gravity; heights from the rail head. Bogie 0 leads (x = +l_c), wheelset 0 leads
//! within its bogie; sides are 0 = left (y > 0), 1 = right.

use super::bodies::{Body, BodyRef, Element, Multibody, RotElement};
use super::flexible_wheelset::{AxleBeam, AxleModes};
use crate::bearing::geometry::G as GRAVITY;
use crate::config::vehicle::Directional;
use crate::config::VehicleSpec;

/// Index of each body in [`VehicleLayout::mb`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BodyIndex {
    pub car: usize,
    pub bogies: [usize; 2],
    /// `[bogie][axle]`
    pub wheelsets: [[usize; 2]; 2],
    /// `[bogie][axle][side]`
    pub boxes: [[[usize; 2]; 2]; 2],
}

/// Geometry needed by the coupled model, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleGeometry {
    /// Half the bogie-centre distance, m.
    pub lc: f64,
    /// Half the bogie wheelbase, m.
    pub lt: f64,
    /// Half the journal (bearing-centre) spacing, m.
    pub dj: f64,
    /// Half the primary lateral span, m.
    pub dp: f64,
    /// Half the secondary lateral span, m.
    pub ds: f64,
    /// Half the contact-point spacing, m.
    pub b: f64,
    pub wheel_radius: f64,
    pub car_cg: f64,
    pub bogie_cg: f64,
    pub secondary_height: f64,
}

/// The elastic modes of the four wheelsets (all alike) and where their coordinates sit.
#[derive(Debug, Clone)]
pub struct FlexLayout {
    pub modes: AxleModes,
    /// `[bogie][axle]`: state index of the first vertical-plane (y–z) mode; the longitudinal-plane
    /// (y–x) modes follow the vertical ones.
    pub start: [[usize; 2]; 2],
}

impl FlexLayout {
    pub fn modes(&self) -> usize {
        self.modes.omega.len()
    }
}

#[derive(Debug, Clone)]
pub struct VehicleLayout {
    /// Flexible wheelsets, when the vehicle file has them.
    pub flex: Option<FlexLayout>,
    pub mb: Multibody,
    pub idx: BodyIndex,
    pub geo: VehicleGeometry,
    /// Number of state entries used by the vehicle (its DOFs start at `offset`).
    pub dofs: usize,
    pub offset: usize,
}

/// Side sign: +1 left (y > 0), −1 right.
pub const SIDE_SIGN: [f64; 2] = [1.0, -1.0];

/// One axle box's place: its body, its bogie, the wheelset's x on the bogie and the side sign.
struct BoxMount {
    name: String,
    bx: usize,
    bogie: usize,
    xw_rel: f64,
    y: f64,
}

/// Translational directions of a [`Directional`] as [x, y, z].
pub(crate) fn xyz(d: &Directional) -> [f64; 3] {
    [d.longitudinal, d.lateral, d.vertical]
}

/// The primary spring and damper and the axle-box guidance between a box and its bogie frame.
/// Without `axle_box.restraint` they act together at the bearing centre (the box's tilts are held
/// by the bearing alone); with it the spring acts at its seat above the bearing and the guidance
/// at the rotary arm's node, whose rubber adds its conical stiffness and its damping.
fn add_box_restraints(mb: &mut Multibody, v: &VehicleSpec, geo: &VehicleGeometry, at: &BoxMount) {
    let (ps, guidance) = (
        &v.primary_suspension,
        xyz(&v.axle_box.guidance_stiffness_n_per_m),
    );
    let axle_z = geo.wheel_radius - geo.bogie_cg;
    let (bx, y, xw) = (at.bx, at.y, at.xw_rel);
    let Some(r) = &v.axle_box.restraint else {
        // The primary span on the box side: the box's own lever arm does not matter when only
        // the bearing holds its tilts, so spring and guidance share one element.
        let s = xyz(&ps.stiffness_n_per_m);
        mb.elements.push(Element {
            name: format!("primary {}", at.name),
            a: BodyRef::Body(bx),
            ra: [0.0, y * (geo.dp - geo.dj), 0.0],
            b: BodyRef::Body(at.bogie),
            rb: [xw, y * geo.dp, axle_z],
            k: [s[0] + guidance[0], s[1] + guidance[1], s[2] + guidance[2]],
            c: xyz(&ps.damping_n_s_per_m),
        });
        return;
    };
    let h = r.spring_seat_height_m;
    mb.elements.push(Element {
        name: format!("primary {}", at.name),
        a: BodyRef::Body(bx),
        ra: [0.0, y * (geo.dp - geo.dj), h],
        b: BodyRef::Body(at.bogie),
        rb: [xw, y * geo.dp, axle_z + h],
        k: xyz(&ps.stiffness_n_per_m),
        c: xyz(&ps.damping_n_s_per_m),
    });
    // The arm points from the bearing towards the bogie centre.
    let node = [-xw.signum() * r.arm_length_m, 0.0, r.node_height_m];
    mb.elements.push(Element {
        name: format!("guidance node {}", at.name),
        a: BodyRef::Body(bx),
        ra: node,
        b: BodyRef::Body(at.bogie),
        rb: [xw + node[0], y * geo.dj, axle_z + node[2]],
        k: guidance,
        c: guidance.map(|k| r.node_damping(k)),
    });
    // Conical about x and z; about the node's own (lateral) axis the arm swings freely, as the
    // box's pitch is not a coordinate.
    let kc = r.node_conical_stiffness_n_m_per_rad;
    mb.rot_elements.push(RotElement {
        name: format!("guidance node conical {}", at.name),
        a: BodyRef::Body(bx),
        b: BodyRef::Body(at.bogie),
        k: [kc, 0.0, kc],
        c: [r.node_damping(kc), 0.0, r.node_damping(kc)],
    });
}

impl VehicleLayout {
    /// Assemble the bodies and suspensions; the vehicle's DOFs take state indices from `offset`.
    pub fn new(v: &VehicleSpec, offset: usize) -> Self {
        let g = &v.geometry;
        let geo = VehicleGeometry {
            lc: g.bogie_centre_distance_m / 2.0,
            lt: g.bogie_wheelbase_m / 2.0,
            dj: g.journal_spacing_m / 2.0,
            dp: g.primary_lateral_span_m / 2.0,
            ds: g.secondary_lateral_span_m / 2.0,
            b: v.wheel_rail.contact_spacing_m / 2.0,
            wheel_radius: v.wheelset.wheel_diameter_m / 2.0,
            car_cg: g.car_body_cg_height_m,
            bogie_cg: g.bogie_cg_height_m,
            secondary_height: g.secondary_height_m,
        };
        let mut next = offset;
        let mut take = |mask: [bool; 6]| -> [Option<usize>; 6] {
            let mut d = [None; 6];
            for (di, m) in d.iter_mut().zip(mask) {
                if m {
                    *di = Some(next);
                    next += 1;
                }
            }
            d
        };
        let i3 = |i: &crate::config::vehicle::Inertia3| [i.roll, i.pitch, i.yaw];
        let mut bodies = Vec::new();
        // Car body and bogies: lateral, vertical, roll, pitch, yaw.
        let five = [false, true, true, true, true, true];
        bodies.push(Body {
            name: "car body".into(),
            dofs: take(five),
            mass: v.car_body.mass_kg,
            inertia: i3(&v.car_body.inertia_kg_m2),
        });
        let car = 0;
        let mut bogies = [0; 2];
        for (i, bg) in bogies.iter_mut().enumerate() {
            *bg = bodies.len();
            bodies.push(Body {
                name: format!("bogie {}", i + 1),
                dofs: take(five),
                mass: v.bogie_frame.mass_kg,
                inertia: i3(&v.bogie_frame.inertia_kg_m2),
            });
        }
        // Wheelsets: lateral, vertical, roll, yaw (spin is kinematic).
        let mut wheelsets = [[0; 2]; 2];
        for (i, row) in wheelsets.iter_mut().enumerate() {
            for (j, w) in row.iter_mut().enumerate() {
                *w = bodies.len();
                bodies.push(Body {
                    name: format!("wheelset {}", 2 * i + j + 1),
                    dofs: take([false, true, true, true, false, true]),
                    mass: v.wheelset.mass_kg,
                    inertia: i3(&v.wheelset.inertia_kg_m2),
                });
            }
        }
        // Axle boxes: three translations and the two tilts on the bearing (roll about x, yaw
        // about z). Pitch about the axle is not a coordinate: the primary spring and guidance act
        // at the bearing centre here, so nothing couples it to the bearing (the swing arm's
        // kinematics is not modelled; its mass share belongs in the box's mass).
        let tilt = v
            .axle_box
            .tilt_inertia_kg_m2
            .unwrap_or(v.axle_box.pitch_inertia_kg_m2);
        let yaw = v.axle_box.yaw_inertia_kg_m2.unwrap_or(tilt);
        let mut boxes = [[[0; 2]; 2]; 2];
        for (i, bi) in boxes.iter_mut().enumerate() {
            for (j, bij) in bi.iter_mut().enumerate() {
                for (s, bx) in bij.iter_mut().enumerate() {
                    *bx = bodies.len();
                    bodies.push(Body {
                        name: format!(
                            "axle box {} {}",
                            2 * i + j + 1,
                            if s == 0 { "left" } else { "right" }
                        ),
                        dofs: take([true, true, true, true, false, true]),
                        mass: v.axle_box.mass_kg,
                        inertia: [tilt, v.axle_box.pitch_inertia_kg_m2, yaw],
                    });
                }
            }
        }
        let flex = v.wheelset.flexible.as_ref().map(|f| {
            let modes = AxleBeam::from_spec(f, geo.b).modes(
                geo.b,
                geo.dj,
                f.max_mode_frequency_hz,
                f.modal_damping_ratio,
            );
            let n = modes.omega.len();
            let mut start = [[0; 2]; 2];
            for row in start.iter_mut() {
                for s in row.iter_mut() {
                    *s = next;
                    next += 2 * n;
                }
            }
            FlexLayout { modes, start }
        });
        let dofs = next - offset;
        let mut mb = Multibody {
            bodies,
            ..Default::default()
        };
        let ss = &v.secondary_suspension;
        for i in 0..2 {
            let xb = if i == 0 { geo.lc } else { -geo.lc };
            for (j, axle_boxes) in boxes[i].iter().enumerate() {
                let xw_rel = if j == 0 { geo.lt } else { -geo.lt };
                for (s, (&bx, &y)) in axle_boxes.iter().zip(&SIDE_SIGN).enumerate() {
                    let at = BoxMount {
                        name: format!("{} {}", 2 * i + j + 1, s),
                        bx,
                        bogie: bogies[i],
                        xw_rel,
                        y,
                    };
                    add_box_restraints(&mut mb, v, &geo, &at);
                }
            }
            for (s, &y) in SIDE_SIGN.iter().enumerate() {
                let rb = [0.0, y * geo.ds, geo.secondary_height - geo.bogie_cg];
                let rc = [xb, y * geo.ds, geo.secondary_height - geo.car_cg];
                mb.elements.push(Element {
                    name: format!("secondary {} {}", i + 1, s),
                    a: BodyRef::Body(bogies[i]),
                    ra: rb,
                    b: BodyRef::Body(car),
                    rb: rc,
                    k: xyz(&ss.stiffness_n_per_m),
                    c: xyz(&ss.damping_n_s_per_m),
                });
                // The yaw damper: a linear longitudinal damper at the air spring, with no series
                // stiffness and no blow-off (a simplification: real dampers turn spring-like
                // above a few Hz; docs/references.md §31).
                if ss.yaw_damper_n_s_per_m > 0.0 {
                    mb.elements.push(Element {
                        name: format!("yaw damper {} {}", i + 1, s),
                        a: BodyRef::Body(bogies[i]),
                        ra: rb,
                        b: BodyRef::Body(car),
                        rb: rc,
                        k: [0.0; 3],
                        c: [ss.yaw_damper_n_s_per_m, 0.0, 0.0],
                    });
                }
            }
            if ss.anti_roll_bar_n_m_per_rad > 0.0 {
                mb.rot_elements.push(RotElement {
                    name: format!("anti-roll bar {}", i + 1),
                    a: BodyRef::Body(bogies[i]),
                    b: BodyRef::Body(car),
                    k: [ss.anti_roll_bar_n_m_per_rad, 0.0, 0.0],
                    c: [0.0; 3],
                });
            }
        }
        VehicleLayout {
            flex,
            mb,
            idx: BodyIndex {
                car,
                bogies,
                wheelsets,
                boxes,
            },
            geo,
            dofs,
            offset,
        }
    }

    /// Mass diagonal of a state of `n` entries: the bodies' masses and inertias and the unit
    /// modal masses of the wheelsets' elastic modes.
    pub fn mass_diagonal(&self, n: usize) -> Vec<f64> {
        let mut m = self.mb.mass_diagonal(n);
        if let Some(fl) = &self.flex {
            for s in fl.start.iter().flatten() {
                m[*s..*s + 2 * fl.modes()].fill(1.0);
            }
        }
        m
    }

    /// State indices of the wheelsets' elastic modes.
    pub fn modal_dofs(&self) -> Vec<usize> {
        self.flex.as_ref().map_or(Vec::new(), |fl| {
            fl.start
                .iter()
                .flatten()
                .flat_map(|&s| s..s + 2 * fl.modes())
                .collect()
        })
    }

    /// The elastic modes' own stiffness and damping, −ω² q − 2ζω q̇, added to `out`.
    pub fn add_modal_forces(&self, x: &[f64], v: &[f64], out: &mut [f64]) {
        if let Some(fl) = &self.flex {
            let z = fl.modes.damping_ratio;
            for &s in fl.start.iter().flatten() {
                for plane in 0..2 {
                    for (k, &w) in fl.modes.omega.iter().enumerate() {
                        let q = s + plane * fl.modes() + k;
                        out[q] -= w * w * x[q] + 2.0 * z * w * v[q];
                    }
                }
            }
        }
    }

    /// Gravity on every body's vertical coordinate, added to `out`.
    /// Quasi-static body forces m·a on every body, from an acceleration [lateral y, vertical z]
    /// of the frame the bodies are measured in (gravity and, in a curve, the centripetal
    /// acceleration, both resolved in the track plane: [`super::coupled::Curve`]).
    pub fn add_body_acceleration(&self, acc: [f64; 2], out: &mut [f64]) {
        for b in &self.mb.bodies {
            if let Some(i) = b.dofs[1] {
                out[i] += b.mass * acc[0];
            }
            if let Some(i) = b.dofs[2] {
                out[i] += b.mass * acc[1];
            }
        }
    }

    pub fn add_gravity(&self, out: &mut [f64]) {
        for b in &self.mb.bodies {
            if let Some(i) = b.dofs[2] {
                out[i] -= b.mass * GRAVITY;
            }
        }
    }

    /// Longitudinal position of wheelset (bogie i, axle j) relative to the car body centre, m.
    pub fn wheelset_x(&self, i: usize, j: usize) -> f64 {
        let xb = if i == 0 { self.geo.lc } else { -self.geo.lc };
        xb + if j == 0 { self.geo.lt } else { -self.geo.lt }
    }

    /// Total mass carried by the eight bearings: car body, bogie frames and axle boxes, kg.
    pub fn bearing_borne_mass(&self) -> f64 {
        let b = &self.mb.bodies;
        b[self.idx.car].mass
            + self.idx.bogies.iter().map(|&i| b[i].mass).sum::<f64>()
            + self
                .idx
                .boxes
                .iter()
                .flatten()
                .flatten()
                .map(|&i| b[i].mass)
                .sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{self, VehicleSpec};
    use crate::dynamics::bodies::BodyRef;

    fn layout() -> (VehicleSpec, VehicleLayout) {
        let v = config::load::<VehicleSpec>("vehicle", "crh-paper")
            .unwrap()
            .value;
        let l = VehicleLayout::new(&v, 0);
        (v, l)
    }

    #[test]
    fn dof_count_and_masses() {
        let (v, l) = layout();
        // 5 + 2×5 + 4×4 + 8×5 = 71 with rigid wheelsets.
        assert!(l.flex.is_none());
        assert_eq!(l.dofs, 71);
        // Flexible wheelsets add 4 wheelsets × 2 planes × the elastic modes below 2 kHz.
        let vf = config::load::<VehicleSpec>("vehicle", "crh-paper-flexible")
            .unwrap()
            .value;
        let lf = VehicleLayout::new(&vf, 0);
        let nm = lf.flex.as_ref().map_or(0, |f| f.modes());
        assert!(nm >= 8, "{nm} bending modes below 2 kHz");
        assert_eq!(lf.dofs, 71 + 8 * nm);
        assert_eq!(
            lf.mass_diagonal(lf.dofs)
                .iter()
                .filter(|&&m| m == 1.0)
                .count(),
            8 * nm
        );
        let m = l.mass_diagonal(l.dofs);
        assert!(m.iter().all(|&x| x > 0.0));
        let per_bearing = l.bearing_borne_mass() / 8.0 * GRAVITY;
        // Car body, bogies and boxes over 8 bearings: (33786 + 2·2056 + 8·60)/8 · g = 47.05 kN.
        let expect = (v.car_body.mass_kg + 2.0 * v.bogie_frame.mass_kg + 8.0 * v.axle_box.mass_kg)
            / 8.0
            * GRAVITY;
        assert!((per_bearing - expect).abs() < 1e-9);
    }

    #[test]
    fn static_sag_with_boxes_held_matches_series_springs() {
        // Hold the axle boxes (replace them by ground) and load by gravity: each bogie sinks by
        // (W_c/2 + W_b)/(4 k_p) and the car body by that plus W_c/(4 k_s).
        let (v, mut l) = layout();
        for e in l.mb.elements.iter_mut() {
            if let BodyRef::Body(a) = e.a {
                if l.idx.boxes.iter().flatten().flatten().any(|&b| b == a) {
                    e.a = BodyRef::Ground;
                }
            }
        }
        let n = l.dofs;
        // Linear statics K x = F by a dense solve on the element forces (linear in x).
        let mut k = nalgebra::DMatrix::<f64>::zeros(n, n);
        let zero = vec![0.0; n];
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let mut f = vec![0.0; n];
            l.mb.add_element_forces(&e, &zero, &mut f);
            for i in 0..n {
                k[(i, j)] = -f[i];
            }
        }
        // Held boxes and the wheelsets (their bearings and contacts are not part of the layout)
        // have no stiffness here: pin them.
        let pinned: Vec<usize> = l
            .idx
            .boxes
            .iter()
            .flatten()
            .flatten()
            .chain(l.idx.wheelsets.iter().flatten())
            .copied()
            .collect();
        for i in &pinned {
            for d in l.mb.bodies[*i].dofs.iter().flatten() {
                k[(*d, *d)] = 1.0;
            }
        }
        for d in l.modal_dofs() {
            k[(d, d)] = 1.0;
        }
        let mut f = vec![0.0; n];
        l.add_gravity(&mut f);
        for i in &pinned {
            for d in l.mb.bodies[*i].dofs.iter().flatten() {
                f[*d] = 0.0;
            }
        }
        let x = k.lu().solve(&nalgebra::DVector::from_vec(f)).unwrap();
        let wc = v.car_body.mass_kg * GRAVITY;
        let wb = v.bogie_frame.mass_kg * GRAVITY;
        let ks = v.secondary_suspension.stiffness_n_per_m.vertical;
        let kp = v.primary_suspension.stiffness_n_per_m.vertical;
        let bogie_sag = (wc / 2.0 + wb) / (4.0 * kp);
        let car_sag = bogie_sag + wc / (4.0 * ks);
        let zc = x[l.mb.bodies[l.idx.car].dofs[2].unwrap()];
        let zb = x[l.mb.bodies[l.idx.bogies[0]].dofs[2].unwrap()];
        // Exact for this linear, symmetric layout (1e-9 relative).
        assert!(
            (zb + bogie_sag).abs() < 1e-9 * bogie_sag,
            "{zb} vs {bogie_sag}"
        );
        assert!((zc + car_sag).abs() < 1e-9 * car_sag, "{zc} vs {car_sag}");
        // No roll, pitch or yaw from a symmetric load.
        for b in [l.idx.car, l.idx.bogies[0], l.idx.bogies[1]] {
            for d in 3..6 {
                if let Some(i) = l.mb.bodies[b].dofs[d] {
                    assert!(
                        x[i].abs() < 1e-12,
                        "{} coordinate {d}: {}",
                        l.mb.bodies[b].name,
                        x[i]
                    );
                }
            }
        }
    }
}
