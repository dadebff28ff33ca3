//! The fluid's constitutive physics: barotropic equations of state ([`eos`]), one fluid or two
//! in pressure equilibrium ([`mixture`]), laminar
//! viscosity ([`viscosity`]), and the exact barotropic Riemann solution that validates the
//! fluxes ([`exact_riemann`]).

pub mod eos;
pub mod exact_riemann;
pub mod mixture;
pub mod viscosity;
