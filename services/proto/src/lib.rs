//! SSL (RoboCup Small Size League) wire messages, written by hand with `prost` derives.
//!
//! Every message, field number, type and label follows `ssl-protocols.md`; nothing is generated
//! at build time. Conventions shared by all modules:
//!
//! * Message and enum names follow prost-build's CamelCase (`SSL_WrapperPacket` ->
//!   [`vision::SslWrapperPacket`], `grSim_Packet` -> [`grsim::GrSimPacket`]).
//! * proto2 `required` scalars are plain fields, `optional` scalars are `Option<T>`, required
//!   messages are plain fields, optional messages `Option<M>`, repeated ones `Vec<T>`.
//! * prost does not reject a packet that lacks a required field: the field keeps its default.
//! * Enum fields are stored as raw `i32` so that values unknown to this crate still decode. prost
//!   generates `field()` (falls back to the enum's first variant) and `set_field()`; this crate
//!   adds `known_field()`, which returns `None` for unset or unknown values.
//! * Unknown field numbers are skipped on decode (and not re-encoded).
//!
//! The only I/O lives in [`log`], over generic `Read`/`Write`/`Seek`.
#![deny(missing_docs)]

pub mod game_event;
pub mod grsim;
pub mod log;
pub mod referee;
pub mod sim;
pub mod tracked;
pub mod vision;

pub use prost::Message;

#[cfg(test)]
mod fuzz_tests;
#[cfg(test)]
mod wire;

/// Converts a raw wire enum value into `E`, `None` if this crate does not know the value.
fn known<E: TryFrom<i32>>(raw: i32) -> Option<E> {
    E::try_from(raw).ok()
}

/// Like [`known`] for an optional field: `None` if unset or unknown.
fn known_opt<E: TryFrom<i32>>(raw: Option<i32>) -> Option<E> {
    raw.and_then(known)
}
