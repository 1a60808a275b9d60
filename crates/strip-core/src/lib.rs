//! Two-dimensional section hydrodynamics for strip theory.
//!
//! Pure Rust, no Python: section geometry and panelling, the deep-water free-surface Green
//! function, the Frank close-fit radiation and diffraction solver (irregular frequencies
//! removed by an interior-waterline lid; every solve energy-checked and refined where its
//! damping disagrees with the radiated energy flux), the Haskind body quadrature and the
//! infinite-frequency problem, a parallel batch over sections and frequencies (one frequency
//! grid per section for the radiation-only path), and the Michell thin-ship steady wave
//! profile along the hull.
//! Every entry point returns `Result`; nothing here panics on user data.

pub mod batch;
pub mod error;
pub mod geometry;
pub mod green;
mod lu;
pub mod solver;
pub mod special;
pub mod thin_ship;
pub mod time_domain;

pub use batch::{prepare_sections, prepare_sections_with, solve_many, solve_radiation_grid, StationGrid};
pub use error::CoreError;
pub use geometry::{PanelOptions, SectionGeometry, DEFAULT_BODY_PANELS, MAX_BODY_PANELS};
pub use solver::{
    factor_solve_only, Assembled, CloseFit, DiffractionResult, FrequencyResult, InfiniteFrequencyResult, Panelling, Quadrature, RadiationResult,
    far_field_damping, SectionSolver, Wave, DOFS, ENERGY_FLOOR, ENERGY_RELATIVE_TOLERANCE, ROUNDOFF_FLOOR, VALIDATED_NU_HALF_BEAM,
};
