//! Track file (`profiles/tracks/*.yaml`): rails, fasteners and the foundation under them.

use super::validate::{Validate, Validator};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Track gauge, m (1.435 standard gauge).
    pub gauge_m: f64,
    pub rail: RailSpec,
    pub fastener: FastenerSpec,
    pub foundation: FoundationSpec,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RailSpec {
    /// Rail section name, e.g. CHN60.
    pub section: String,
    pub mass_per_m_kg: f64,
    pub youngs_modulus_pa: f64,
    pub poisson_ratio: f64,
    pub area_m2: f64,
    /// Second moment of area for vertical bending (about the horizontal axis), m⁴.
    pub second_moment_vertical_m4: f64,
    /// Second moment of area for lateral bending (about the vertical axis), m⁴.
    pub second_moment_lateral_m4: f64,
    /// Saint-Venant torsion constant, m⁴.
    pub torsion_constant_m4: f64,
    /// Polar mass moment of inertia per metre, kg·m²/m.
    pub polar_inertia_kg_m2_per_m: f64,
    /// Width of the rail foot, m (spreads the pad into a resistance to rail roll).
    pub foot_width_m: f64,
    /// Height of the wheel contact point on the head above the shear centre, m.
    pub head_above_shear_centre_m: f64,
    /// Depth of the rail foot (where the lateral fastener acts) below the shear centre, m.
    pub foot_below_shear_centre_m: f64,
}

/// A spring with a parallel viscous damper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct KelvinSpec {
    pub stiffness_n_per_m: f64,
    pub damping_n_s_per_m: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FastenerSpec {
    /// Distance between rail supports along the track, m.
    pub spacing_m: f64,
    /// Vertical pad/fastener stiffness and damping per support per rail.
    pub vertical: KelvinSpec,
    /// Lateral stiffness and damping per support per rail.
    pub lateral: KelvinSpec,
}

/// What is under the fasteners, per support (fastener span) and rail.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum FoundationSpec {
    /// Rail on pads on a rigid base (no foundation dynamics): the idealisation of the classical
    /// beam-on-elastic-foundation checks.
    Rigid {},
    /// Slab track (CRTS II): the slab rests on CA mortar on the subgrade.
    Slab {
        /// Slab mass carried per support per rail, kg.
        slab_mass_per_support_kg: f64,
        ca_mortar: KelvinSpec,
        subgrade: KelvinSpec,
    },
    /// Sleepers on ballast (Zhai's five-parameter ballast model).
    Ballasted {
        /// Sleeper mass per rail (half a sleeper), kg.
        sleeper_mass_per_rail_kg: f64,
        /// Vibrating ballast mass under one rail seat, kg.
        ballast_mass_kg: f64,
        ballast: KelvinSpec,
        subgrade: KelvinSpec,
    },
}

impl Validate for TrackSpec {
    fn validate(&self, v: &mut Validator) {
        if self.name.trim().is_empty() {
            v.fail("name", "\"\"", "must not be empty");
        }
        v.range("gauge_m", self.gauge_m, 0.6, 2.0);
        v.item("rail", &self.rail);
        v.item("fastener", &self.fastener);
        v.item("foundation", &self.foundation);
    }
}

impl Validate for RailSpec {
    fn validate(&self, v: &mut Validator) {
        // Upper bounds: generous multiples of real rails (CHN60: 60.64 kg/m, 2.06e11 Pa,
        // 7.7e-3 m², 3.2e-5 m⁴), so that a unit slip or a 1e300 is refused.
        v.positive_at_most("mass_per_m_kg", self.mass_per_m_kg, 500.0, " kg/m");
        v.positive_at_most("youngs_modulus_pa", self.youngs_modulus_pa, 1e12, " Pa");
        v.open_range("poisson_ratio", self.poisson_ratio, 0.0, 0.5);
        v.positive_at_most("area_m2", self.area_m2, 0.1, " m²");
        v.positive_at_most(
            "second_moment_vertical_m4",
            self.second_moment_vertical_m4,
            1e-2,
            " m⁴",
        );
        v.positive_at_most(
            "second_moment_lateral_m4",
            self.second_moment_lateral_m4,
            1e-2,
            " m⁴",
        );
        v.positive_at_most("torsion_constant_m4", self.torsion_constant_m4, 1e-2, " m⁴");
        v.positive_at_most(
            "polar_inertia_kg_m2_per_m",
            self.polar_inertia_kg_m2_per_m,
            100.0,
            " kg·m²/m",
        );
        v.range("foot_width_m", self.foot_width_m, 0.05, 0.3);
        v.range(
            "head_above_shear_centre_m",
            self.head_above_shear_centre_m,
            0.0,
            0.3,
        );
        v.range(
            "foot_below_shear_centre_m",
            self.foot_below_shear_centre_m,
            0.0,
            0.2,
        );
    }
}

/// Largest stiffness of a track element per support, N/m (100 × the stiffest real element,
/// CA mortar ≈ 1e9 N/m per support): beyond it the element is rigid for the model.
pub const MAX_TRACK_STIFFNESS_N_PER_M: f64 = 1e11;
/// Largest damping of a track element per support, N·s/m.
pub const MAX_TRACK_DAMPING_N_S_PER_M: f64 = 1e8;

impl Validate for KelvinSpec {
    fn validate(&self, v: &mut Validator) {
        v.positive_at_most(
            "stiffness_n_per_m",
            self.stiffness_n_per_m,
            MAX_TRACK_STIFFNESS_N_PER_M,
            " N/m (a rigid base is `foundation: {type: rigid}`)",
        );
        v.non_negative_at_most(
            "damping_n_s_per_m",
            self.damping_n_s_per_m,
            MAX_TRACK_DAMPING_N_S_PER_M,
            " N·s/m",
        );
    }
}

impl Validate for FastenerSpec {
    fn validate(&self, v: &mut Validator) {
        v.range("spacing_m", self.spacing_m, 0.3, 1.5);
        v.item("vertical", &self.vertical);
        v.item("lateral", &self.lateral);
    }
}

impl Validate for FoundationSpec {
    fn validate(&self, v: &mut Validator) {
        match self {
            FoundationSpec::Rigid {} => {}
            FoundationSpec::Slab {
                slab_mass_per_support_kg,
                ca_mortar,
                subgrade,
            } => {
                v.positive_at_most(
                    "slab_mass_per_support_kg",
                    *slab_mass_per_support_kg,
                    1e5,
                    " kg",
                );
                v.item("ca_mortar", ca_mortar);
                v.item("subgrade", subgrade);
            }
            FoundationSpec::Ballasted {
                sleeper_mass_per_rail_kg,
                ballast_mass_kg,
                ballast,
                subgrade,
            } => {
                v.positive_at_most(
                    "sleeper_mass_per_rail_kg",
                    *sleeper_mass_per_rail_kg,
                    1e4,
                    " kg",
                );
                v.positive_at_most("ballast_mass_kg", *ballast_mass_kg, 1e5, " kg");
                v.item("ballast", ballast);
                v.item("subgrade", subgrade);
            }
        }
    }
}
