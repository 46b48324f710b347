//! The numerical-health sentence of the readable reports (see [`crate::dynamics::health`]).

use super::Report;

impl Report {
    /// One paragraph on the numerical health of the conditions, or `None` for reports made
    /// before model revision 3 (no health figures). Unhealthy conditions are a warning that
    /// their loads are not converged in the time step.
    pub fn numerical_health_summary(&self) -> Option<String> {
        let h = self.numerical_health.as_ref()?;
        if h.conditions_checked == 0 {
            return None;
        }
        Some(if h.healthy {
            format!(
                "Numerical health: all {} conditions pass the step-rate check (worst: {:.2e} of the fluctuation energy of {} above a quarter of the step rate in condition {}; threshold {:.0e}).",
                h.conditions_checked,
                h.worst_hf_energy_share,
                h.worst_channel,
                h.worst_condition,
                h.threshold
            )
        } else {
            format!(
                "WARNING — numerically unhealthy: {} of {} conditions have more than {:.0e} of a force channel's fluctuation energy above a quarter of the step rate (worst {:.2e}, {} in condition {}). Their loads are not converged in the time step; do not sign off results that depend on them (conditions: {}).",
                h.unhealthy_conditions.len(),
                h.conditions_checked,
                h.threshold,
                h.worst_hf_energy_share,
                h.worst_channel,
                h.worst_condition,
                h.unhealthy_conditions.join(", ")
            )
        })
    }
}
