//! The ring and its contact: the thin inextensible ring on a viscoelastic foundation, its
//! loads and its response, in the order of the model's equations.
//!
//! | module | physics |
//! |---|---|
//! | [`modes`] | the modal basis, eq. (5) |
//! | [`brush`] | the brush model's stress, eq. (10); the slip of a force |
//! | [`contact`] | contact loads, eqs. (3), (8)-(14); the patch specification |
//! | [`response`] | modal projection and evaluation, eqs. (4), (15), (16) |
//! | [`patch`] | the self-consistent geometric patch (C12) |
//! | [`tread`] | the tread as a bonded elastic layer: compliance, spreading, bending |
//! | [`unilateral`] | the unilateral contact: the pressure of a patch that sits on the road |
//! | [`model`] | plan once, solve many: [`crate::Model`] |
//! | [`lateral`] | out of the plane: lateral bending and twist, the lateral brush (Fy, Mz) |
//! | [`mod@reference`] | the slow, obviously correct triple sum of eq. (15) |
//!
//! Each module uses only those above it (flexring-testkit's `tests/module_graph.rs`). The crate root re-exports
//! each under its short path (`flexring::model`, `flexring::response`, ...).

pub mod brush;
pub mod contact;
pub mod lateral;
pub mod model;
pub mod modes;
pub mod patch;
pub mod reference;
pub mod response;
pub mod tread;
pub mod unilateral;
