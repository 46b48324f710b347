//! axlelife: axle-box bearing life of high-speed trains from vehicle–track–bearing coupled
//! dynamics. One module per pipeline stage; see README.md § Design.

pub mod bearing;
pub mod cli;
pub mod config;
pub mod cpu;
pub mod dynamics;
pub mod error;
pub mod excitation;
pub mod fatigue;
#[doc(hidden)]
pub mod fuzzing;
pub mod input;
pub mod life;
pub mod memo;
pub mod plan;
pub mod provenance;
pub mod render;
pub mod report;
pub mod report_io;
pub mod route;
pub mod rules;
pub mod signal;
pub mod table;
pub mod uncertainty;

pub use error::{Error, InputError, Result};
