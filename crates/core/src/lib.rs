//! # sphale-core
//!
//! SPH-ALE (Vila 1999) for barotropic flows: particles exchange numerical fluxes along
//! A_ij = ½(B_i + B_j)∇W_ij. The equations implemented are stated in `shared/SCHEME.md`; every
//! formula in this crate names its section there.
//!
//! How a step flows, module by module: [`case`] → [`particles`] → [`neighbors`] →
//! [`renormalisation`] → [`transport`] → [`flux`] → [`scheme`] → [`integrate`] →
//! [`simulation`] → [`output`].
#![warn(missing_docs)]

pub mod case;
pub mod diagnostics;
pub mod domain;
pub mod eos;
pub mod exact;
pub mod fields;
pub mod flux;
pub mod integrate;
pub mod kernel;
pub mod mirror;
pub mod monitor;
pub mod neighbors;
#[cfg(feature = "hdf5")]
pub mod output;
pub mod particles;
pub mod renormalisation;
pub mod scheme;
pub mod sensors;
pub mod simulation;
pub mod transport;
pub mod viscosity;
pub mod walls;

pub use domain::Domain;

/// A D-dimensional vector of f64.
pub type Vector<const D: usize> = nalgebra::SVector<f64, D>;
/// A D×D matrix of f64.
pub type Matrix<const D: usize> = nalgebra::SMatrix<f64, D, D>;

/// The crate version written into output files.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
