//! What flexring's tests, examples and benches share (not part of any API, `publish = false`):
//!
//! | module | what |
//! |---|---|
//! | [`alloc`] | the counting allocator of the allocation-free tests |
//! | [`module_graph`] | the check that every crate's modules, and the workspace's crates, depend on each other one way |
//!
//! It depends on the core only, so every crate may take it as a dev-dependency without a
//! cycle through the benches or the bindings; no product crate depends on it. The shared
//! records are the core's [`flexring::sensor::record`].

pub mod alloc;
pub mod module_graph;

pub use alloc::{Counting, allocations};
