//! The frames the stages exchange over iceoryx2, their service names, the stack's iceoryx2
//! configuration, and the conversions between frames and domain types.
//!
//! **Architecture Invariant:** this is the only crate that knows the frame layout. Every frame is
//! `#[repr(C)]`, fixed capacity with a count, pointer-free, carries a versioned type name and has
//! its size and the offset of every field pinned by `const` assertions (`pin_layout!`): a layout
//! change that forgets to bump the version fails to compile. Read back, a robot or ball with a
//! non-finite number is dropped and counted ([`Checked`]).

pub mod frames;
mod services;

pub use frames::*;
pub use services::{ipc_config, Topic, TOPIC_CAPACITY};

/// Most robots a team can field in a frame (the rules allow 11; spare capacity for substitutes).
pub const MAX_ROBOTS: usize = 16;
/// Most ball candidates one camera frame carries.
pub const MAX_BALLS: usize = 8;
