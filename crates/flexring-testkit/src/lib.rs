//! What flexring's tests, examples and benches share (not part of any API, `publish = false`):
//!
//! | module | what |
//! |---|---|
//! | [`alloc`] | the counting allocator of the allocation-free tests |
//! | [`records`] | the shared records: one revolution as `flexring signal` makes it, a strain stream at a varying speed, the stream case of BENCHMARKS.md |
//! | [`module_graph`] | the check that every crate's modules, and the workspace's crates, depend on each other one way |
//!
//! It depends on the core only, so every crate may take it as a dev-dependency without a
//! cycle through the benches or the bindings.

pub mod alloc;
pub mod module_graph;
pub mod records;

pub use alloc::{Counting, allocations};
pub use records::{StreamCase, revolution, strain_record, wheel_angle};
