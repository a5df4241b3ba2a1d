//! Test-only protobuf byte builder.
//!
//! Expected bytes in the tests are built from the field numbers of `ssl-protocols.md` with this
//! builder, independently of prost, so a wrong tag, type or label in a message shows up as a
//! byte mismatch.

use prost::Message;
use std::fmt::Debug;

const VARINT: u32 = 0;
const FIXED64: u32 = 1;
const LEN: u32 = 2;
const FIXED32: u32 = 5;

/// A protobuf message under construction, one field at a time, in call order.
#[derive(Clone, Default)]
pub(crate) struct Wire(Vec<u8>);

pub(crate) fn push_varint(buf: &mut Vec<u8>, mut value: u64) {
    while value >= 0x80 {
        buf.push((value as u8 & 0x7f) | 0x80);
        value >>= 7;
    }
    buf.push(value as u8);
}

impl Wire {
    pub(crate) fn new() -> Self {
        Self::default()
    }

    fn key(mut self, field: u32, wire_type: u32) -> Self {
        push_varint(&mut self.0, u64::from((field << 3) | wire_type));
        self
    }

    /// uint32 / uint64 field.
    pub(crate) fn uint(self, field: u32, value: u64) -> Self {
        let mut w = self.key(field, VARINT);
        push_varint(&mut w.0, value);
        w
    }

    /// int32 / int64 / enum field: negative values are sign-extended to 10 bytes.
    pub(crate) fn int(self, field: u32, value: i64) -> Self {
        self.uint(field, value as u64)
    }

    /// sint32 / sint64 field (zigzag).
    pub(crate) fn sint(self, field: u32, value: i64) -> Self {
        self.uint(field, ((value << 1) ^ (value >> 63)) as u64)
    }

    pub(crate) fn bool(self, field: u32, value: bool) -> Self {
        self.uint(field, u64::from(value))
    }

    pub(crate) fn float(self, field: u32, value: f32) -> Self {
        let mut w = self.key(field, FIXED32);
        w.0.extend_from_slice(&value.to_le_bytes());
        w
    }

    pub(crate) fn double(self, field: u32, value: f64) -> Self {
        let mut w = self.key(field, FIXED64);
        w.0.extend_from_slice(&value.to_le_bytes());
        w
    }

    pub(crate) fn bytes(self, field: u32, value: &[u8]) -> Self {
        let mut w = self.key(field, LEN);
        push_varint(&mut w.0, value.len() as u64);
        w.0.extend_from_slice(value);
        w
    }

    pub(crate) fn string(self, field: u32, value: &str) -> Self {
        self.bytes(field, value.as_bytes())
    }

    pub(crate) fn message(self, field: u32, inner: Wire) -> Self {
        self.bytes(field, &inner.0)
    }

    /// A packed repeated varint field.
    pub(crate) fn packed_uints(self, field: u32, values: &[u64]) -> Self {
        let mut payload = Vec::new();
        for &v in values {
            push_varint(&mut payload, v);
        }
        self.bytes(field, &payload)
    }

    /// Appends one unknown field of each wire type, numbered 90+, to check they are skipped.
    pub(crate) fn unknown_fields(self) -> Self {
        self.uint(99, 12345)
            .bytes(98, b"future")
            .float(97, 1.5)
            .double(96, -2.5)
            .int(95, -7)
    }

    pub(crate) fn build(self) -> Vec<u8> {
        self.0
    }
}

/// Checks both directions: `msg` encodes to exactly `expected`, and `expected` decodes to `msg`.
#[track_caller]
pub(crate) fn assert_wire<M: Message + Default + PartialEq + Debug>(msg: &M, expected: Wire) {
    let expected = expected.build();
    assert_eq!(msg.encode_to_vec(), expected, "encoding of {msg:?}");
    let decoded = M::decode(expected.as_slice()).expect("hand-built bytes must decode");
    assert_eq!(&decoded, msg);
}

/// Decodes hand-built bytes that prost must accept.
#[track_caller]
pub(crate) fn decode<M: Message + Default>(bytes: Wire) -> M {
    M::decode(bytes.build().as_slice()).expect("bytes must decode")
}

#[test]
fn builder_matches_protobuf_spec_examples() {
    // The encoding guide's examples: field 1 = 150, field 2 = "testing", sint -1 = 1, int -1.
    assert_eq!(Wire::new().uint(1, 150).build(), [0x08, 0x96, 0x01]);
    assert_eq!(
        Wire::new().string(2, "testing").build(),
        [0x12, 0x07, b't', b'e', b's', b't', b'i', b'n', b'g']
    );
    assert_eq!(Wire::new().sint(1, -1).build(), [0x08, 0x01]);
    assert_eq!(Wire::new().sint(1, 1).build(), [0x08, 0x02]);
    let mut minus_one = vec![0x08];
    minus_one.extend_from_slice(&[0xff; 9]);
    minus_one.push(0x01);
    assert_eq!(Wire::new().int(1, -1).build(), minus_one);
    assert_eq!(Wire::new().float(3, 1.0).build(), [0x1d, 0x00, 0x00, 0x80, 0x3f]);
    assert_eq!(Wire::new().double(1, 1.0).build()[0], 0x09);
}
