//! Dynamics core: flexible track (modal rails on discrete supports), wheel–rail contact, the
//! vehicle's bodies with flexible wheelsets and tilting axle boxes, the bearings in the loop, and
//! the time integrator.

pub mod axlebox;
pub mod bodies;
pub mod cases;
pub mod contact;
pub mod coupled;
pub mod creep;
pub mod dot;
pub mod excitation_input;
pub mod flexible_wheelset;
pub mod health;
pub mod integrator;
pub mod modal_beam;
pub mod observers;
pub mod receptance;
pub mod simulate;
pub mod static_jacobian;
pub mod track;
pub mod track_lateral;
pub mod vehicle;
pub mod vehicle_case;
pub mod wheelset;
pub mod window;
