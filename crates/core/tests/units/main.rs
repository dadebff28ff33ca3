//! Tests of the parts of the engine, one module per source file of `sphale-core`
//! (`src/<folder>/<name>.rs` ↔ `<name>.rs`), through the crate's public interface. They live
//! outside the library so that `cargo test` compiles the library once, not a second time
//! with its own tests in it.

mod case;
mod case_fuzz;
mod diagnostics;
mod eos;
mod exact_riemann;
mod hllc;
mod integrators;
mod kernel;
mod locate;
mod mirror;
mod mixture;
mod muscl;
mod neighbours;
mod output;
mod profiles;
mod renormalisation;
mod sensors;
mod simulation;
mod step_size;
mod wall_lattice;
mod walls;
