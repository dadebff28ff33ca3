//! Lets the crate's test binaries find the right libpython (shared/DEPS.md).
fn main() {
    pyo3_build_config::add_libpython_rpath_link_args();
}
