//! FMU states: the in-memory snapshot behind an `fmi2FMUstate` and its
//! serialized form.
//!
//! Blob layout (all integers little-endian):
//!
//! | bytes | content |
//! | --- | --- |
//! | 8 | magic `FMI2XST\0` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 2 + n | model identifier (u16 length, UTF-8) |
//! | 2 + n | GUID (u16 length, UTF-8) |
//! | 8 | layout identity of the model's state ([`layout_identity`]) |
//! | 8 | payload length |
//! | payload | bincode (fixed-width integers) of `Snapshot` |
//! | 4 | CRC-32 (IEEE) of every byte before it |
//!
//! The CRC only detects accidental damage. What a blob *says* is checked
//! after decoding as well (see `Instance::deserialize`): a blob whose CRC was
//! recomputed after tampering is held to the same rules as values a master
//! sets, and every number of a state taken after initialization must be
//! finite ([`first_non_finite`]).

use bincode::Options;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::model::Model;
use crate::state::State;

/// Leading bytes of a serialized FMU state.
pub const MAGIC: [u8; 8] = *b"FMI2XST\0";
/// Version of the blob's framing (the table above); the model's own shape is
/// the layout identity.
pub const FORMAT_VERSION: u32 = 2;

/// Everything that makes up an instance's FMU state: the model value and
/// the layer's own state. Restoring it continues the run bit for bit.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub(crate) struct Snapshot<M> {
    /// The whole model.
    pub model: M,
    /// Current communication point.
    pub time: f64,
    /// Start time of fmi2SetupExperiment.
    pub start_time: f64,
    /// Stop time of fmi2SetupExperiment, if one was declared.
    pub stop_time: Option<f64>,
    /// State of the state machine.
    pub state: State,
}

fn options() -> impl Options {
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .with_little_endian()
}

fn header(identifier: &str, guid: &str, layout: u64, payload_len: usize) -> Vec<u8> {
    let mut h = Vec::with_capacity(40 + identifier.len() + guid.len());
    h.extend_from_slice(&MAGIC);
    h.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    for s in [identifier, guid] {
        h.extend_from_slice(&(s.len() as u16).to_le_bytes());
        h.extend_from_slice(s.as_bytes());
    }
    h.extend_from_slice(&layout.to_le_bytes());
    h.extend_from_slice(&(payload_len as u64).to_le_bytes());
    h
}

/// Why a blob was not written, not read, or a state's shape not traced.
/// Each message names the reason as the master's log shows it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SnapshotError {
    /// bincode could not encode the model.
    #[error("cannot serialize the model: {0}")]
    Encode(String),
    /// The blob ends inside one of its parts.
    #[error("truncated blob: {len} bytes end inside the {part}")]
    Truncated {
        /// The blob's length.
        len: usize,
        /// The part it ends in (e.g. `payload`).
        part: &'static str,
    },
    /// A text of the header is not UTF-8.
    #[error("the {0} is not UTF-8")]
    NotUtf8(&'static str),
    /// The blob does not start with [`MAGIC`].
    #[error("not a serialized FMU state of fmi2-export (wrong magic)")]
    WrongMagic,
    /// Another [`FORMAT_VERSION`].
    #[error("format version {0} is not supported (expected {FORMAT_VERSION})")]
    Version(u32),
    /// The payload length does not fit this machine's address space.
    #[error("payload length overflows")]
    PayloadOverflow,
    /// Bytes after the CRC, or fewer than the header says.
    #[error("length mismatch: {given} bytes given, the blob has {expected}")]
    Length {
        /// The length passed.
        given: usize,
        /// The length the header implies.
        expected: usize,
    },
    /// The CRC does not match the bytes.
    #[error("CRC mismatch (stored {stored:08x}, computed {computed:08x}): the blob is corrupted")]
    Crc {
        /// The CRC in the blob.
        stored: u32,
        /// The CRC of its bytes.
        computed: u32,
    },
    /// A state of another model.
    #[error("the state belongs to model `{found}`, not `{expected}`")]
    Model {
        /// The blob's model identifier.
        found: String,
        /// This FMU's.
        expected: String,
    },
    /// A state of another version of the model.
    #[error("the state has GUID {found}, this FMU has {expected} (another version of the model)")]
    Guid {
        /// The blob's GUID.
        found: String,
        /// This FMU's.
        expected: String,
    },
    /// A state saved by a build whose model state has another shape.
    #[error(
        "the state's layout {found:016x} is not this build's {expected:016x} \
         (saved by a build whose model state differs)"
    )]
    Layout {
        /// The blob's layout identity.
        found: u64,
        /// This build's.
        expected: u64,
    },
    /// The payload does not decode as the model's state.
    #[error("cannot decode the state: {0}")]
    Decode(String),
    /// serde-reflection could not trace the model's state (a serde shape it
    /// does not support).
    #[error("cannot trace the state's shape: {0}")]
    Shape(String),
    /// The traced shape could not be encoded for hashing.
    #[error("cannot encode the state's shape: {0}")]
    ShapeEncode(String),
}

/// Serializes `snapshot` of the model `identifier`/`guid` into a blob.
pub(crate) fn serialize<M: Model>(
    snapshot: &Snapshot<M>,
    identifier: &str,
    guid: &str,
) -> Result<Vec<u8>, SnapshotError> {
    let payload = options()
        .serialize(snapshot)
        .map_err(|e| SnapshotError::Encode(e.to_string()))?;
    let mut blob = header(identifier, guid, layout_identity::<M>()?, payload.len());
    blob.extend_from_slice(&payload);
    let crc = crc32fast::hash(&blob);
    blob.extend_from_slice(&crc.to_le_bytes());
    Ok(blob)
}

/// A cursor that reports truncation instead of panicking.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, part: &'static str) -> Result<&'a [u8], SnapshotError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or(SnapshotError::Truncated {
            len: self.bytes.len(),
            part,
        })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u16(&mut self, what: &'static str) -> Result<u16, SnapshotError> {
        Ok(u16::from_le_bytes(
            self.take(2, what)?.try_into().expect("2 bytes"),
        ))
    }
    fn u32(&mut self, what: &'static str) -> Result<u32, SnapshotError> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }
    fn u64(&mut self, what: &'static str) -> Result<u64, SnapshotError> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }
    fn text(&mut self, what: &'static str) -> Result<&'a str, SnapshotError> {
        let n = self.u16(what)? as usize;
        std::str::from_utf8(self.take(n, what)?).map_err(|_| SnapshotError::NotUtf8(what))
    }
}

/// Checks a blob (magic, version, length, CRC, model identity, in that
/// order) and decodes its snapshot. Every error names the reason.
pub(crate) fn deserialize<M: Model>(
    blob: &[u8],
    identifier: &str,
    guid: &str,
) -> Result<Snapshot<M>, SnapshotError> {
    let mut r = Reader { bytes: blob, at: 0 };
    if r.take(MAGIC.len(), "magic")? != MAGIC {
        return Err(SnapshotError::WrongMagic);
    }
    let version = r.u32("format version")?;
    if version != FORMAT_VERSION {
        return Err(SnapshotError::Version(version));
    }
    let blob_identifier = r.text("model identifier")?;
    let blob_guid = r.text("GUID")?;
    let blob_layout = r.u64("layout identity")?;
    let payload_len = r.u64("payload length")?;
    let payload_len = usize::try_from(payload_len).map_err(|_| SnapshotError::PayloadOverflow)?;
    let payload = r.take(payload_len, "payload")?;
    let body_len = r.at;
    let crc = r.u32("CRC")?;
    if r.at != blob.len() {
        return Err(SnapshotError::Length {
            given: blob.len(),
            expected: r.at,
        });
    }
    let actual = crc32fast::hash(&blob[..body_len]);
    if crc != actual {
        return Err(SnapshotError::Crc {
            stored: crc,
            computed: actual,
        });
    }
    if blob_identifier != identifier {
        return Err(SnapshotError::Model {
            found: blob_identifier.to_owned(),
            expected: identifier.to_owned(),
        });
    }
    if blob_guid != guid {
        return Err(SnapshotError::Guid {
            found: blob_guid.to_owned(),
            expected: guid.to_owned(),
        });
    }
    let layout = layout_identity::<M>()?;
    if blob_layout != layout {
        return Err(SnapshotError::Layout {
            found: blob_layout,
            expected: layout,
        });
    }
    options()
        .with_limit(payload_len as u64)
        .reject_trailing_bytes()
        .deserialize(payload)
        .map_err(|e| SnapshotError::Decode(e.to_string()))
}

/// The layout identity of `M`'s serialized state: a 64-bit FNV-1a hash of
/// the serde shape of [`Snapshot<M>`] (every container's name, its fields'
/// names and types, array sizes, enum variants; traced once per type with
/// serde-reflection and cached) and [`Model::STATE_REVISION`]. Two builds
/// agree on it exactly when they read each other's payload the same way
/// (up to a change of meaning that the revision must mark).
pub fn layout_identity<M: Model>() -> Result<u64, SnapshotError> {
    use std::any::TypeId;
    use std::sync::Mutex;
    // A few slots, no heap: an FMU library holds one or two models, and a
    // static that allocated would outlive an unloaded library as a leak.
    static CACHE: Mutex<[Option<(TypeId, u64)>; 8]> = Mutex::new([None; 8]);
    let key = TypeId::of::<M>();
    let cached = |slots: &[Option<(TypeId, u64)>; 8]| {
        slots
            .iter()
            .flatten()
            .find(|(k, _)| *k == key)
            .map(|&(_, id)| id)
    };
    if let Some(id) = cached(&CACHE.lock().unwrap_or_else(|e| e.into_inner())) {
        return Ok(id);
    }
    let registry = trace_shape::<Snapshot<M>>()?;
    let bytes = options()
        .serialize(&registry)
        .map_err(|e| SnapshotError::ShapeEncode(e.to_string()))?;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes.iter().chain(&M::STATE_REVISION.to_le_bytes()) {
        h = (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    let mut slots = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(free) = slots.iter_mut().find(|s| s.is_none()) {
        *free = Some((key, h));
    }
    Ok(h)
}

/// The serde shape of `T` (its registry of containers). Enums nested at any
/// depth are traced until every variant is known: each pass over `T` reaches
/// one more variant of each enum still marked incomplete, whose names the
/// previous attempt's error listed.
fn trace_shape<T: DeserializeOwned>() -> Result<serde_reflection::Registry, SnapshotError> {
    use serde_reflection::{Error, Samples, Tracer, TracerConfig};
    const ATTEMPTS: usize = 8;
    const PASSES: usize = 1024;
    let samples = Samples::new();
    let mut enums: Vec<String> = Vec::new();
    for _ in 0..ATTEMPTS {
        let mut tracer = Tracer::new(TracerConfig::default());
        for _ in 0..PASSES {
            tracer
                .trace_type_once::<T>(&samples)
                .map_err(|e| SnapshotError::Shape(e.to_string()))?;
            let mut incomplete = false;
            for name in &enums {
                incomplete |= tracer.check_incomplete_enum(name).is_some();
            }
            if !incomplete {
                break;
            }
        }
        match tracer.registry() {
            Ok(registry) => return Ok(registry),
            Err(Error::MissingVariants(missing)) => enums.extend(missing),
            Err(e) => return Err(SnapshotError::Shape(e.to_string())),
        }
    }
    Err(SnapshotError::Shape(format!(
        "enums {} stay incomplete",
        enums.join(", ")
    )))
}

/// The path of the first NaN or infinite number in `value`'s serde form
/// (e.g. `model.x[3]`), or `None` when every number is finite.
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<String> {
    let mut walk = finite::Walk::default();
    match value.serialize(&mut walk) {
        Ok(()) => None,
        Err(finite::Found(path)) => Some(path),
    }
}

/// A serde serializer that writes nothing and stops at the first non-finite
/// float, reporting where it is.
mod finite {
    use serde::ser::{self, Serialize};

    /// The path of the non-finite number (or a serializer's own message).
    #[derive(Debug)]
    pub struct Found(pub String);

    impl std::fmt::Display for Found {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str(&self.0)
        }
    }
    impl std::error::Error for Found {}
    impl ser::Error for Found {
        fn custom<T: std::fmt::Display>(msg: T) -> Self {
            Found(format!("<{msg}>"))
        }
    }

    /// The walk: the path to the value being visited.
    #[derive(Default)]
    pub struct Walk {
        path: Vec<String>,
    }

    impl Walk {
        fn float(&self, v: f64) -> Result<(), Found> {
            if v.is_finite() {
                Ok(())
            } else {
                Err(Found(format!("{} = {v}", self.path.concat())))
            }
        }
        fn visit<T: Serialize + ?Sized>(&mut self, part: String, v: &T) -> Result<(), Found> {
            self.path.push(part);
            v.serialize(&mut *self)?;
            self.path.pop();
            Ok(())
        }
        fn field(&self, name: &str) -> String {
            if self.path.is_empty() {
                name.to_string()
            } else {
                format!(".{name}")
            }
        }
    }

    /// A compound being walked: its elements are numbered.
    pub struct Compound<'a> {
        walk: &'a mut Walk,
        index: usize,
    }

    macro_rules! ok {
        ($($name:ident: $t:ty),*) => {
            $(fn $name(self, _v: $t) -> Result<(), Found> { Ok(()) })*
        };
    }

    impl<'a> ser::Serializer for &'a mut Walk {
        type Ok = ();
        type Error = Found;
        type SerializeSeq = Compound<'a>;
        type SerializeTuple = Compound<'a>;
        type SerializeTupleStruct = Compound<'a>;
        type SerializeTupleVariant = Compound<'a>;
        type SerializeMap = Compound<'a>;
        type SerializeStruct = Compound<'a>;
        type SerializeStructVariant = Compound<'a>;

        ok!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
            serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
            serialize_u64: u64, serialize_char: char, serialize_str: &str,
            serialize_bytes: &[u8]);

        fn serialize_f32(self, v: f32) -> Result<(), Found> {
            self.float(f64::from(v))
        }
        fn serialize_f64(self, v: f64) -> Result<(), Found> {
            self.float(v)
        }
        fn serialize_none(self) -> Result<(), Found> {
            Ok(())
        }
        fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Found> {
            v.serialize(self)
        }
        fn serialize_unit(self) -> Result<(), Found> {
            Ok(())
        }
        fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
            Ok(())
        }
        fn serialize_unit_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
        ) -> Result<(), Found> {
            Ok(())
        }
        fn serialize_newtype_struct<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            v: &T,
        ) -> Result<(), Found> {
            v.serialize(self)
        }
        fn serialize_newtype_variant<T: Serialize + ?Sized>(
            self,
            _: &'static str,
            _: u32,
            variant: &'static str,
            v: &T,
        ) -> Result<(), Found> {
            let part = self.field(variant);
            self.visit(part, v)
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
            Ok(Compound {
                walk: self,
                index: 0,
            })
        }
        fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Found> {
            Ok(Compound {
                walk: self,
                index: 0,
            })
        }
        fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
            Ok(Compound {
                walk: self,
                index: 0,
            })
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Compound<'a>, Found> {
            Ok(Compound {
                walk: self,
                index: 0,
            })
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
            Ok(Compound {
                walk: self,
                index: 0,
            })
        }
        fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
            Ok(Compound {
                walk: self,
                index: 0,
            })
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Compound<'a>, Found> {
            Ok(Compound {
                walk: self,
                index: 0,
            })
        }
    }

    impl Compound<'_> {
        fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
            let part = format!("[{}]", self.index);
            self.index += 1;
            self.walk.visit(part, v)
        }
        fn named<T: Serialize + ?Sized>(&mut self, name: &str, v: &T) -> Result<(), Found> {
            let part = self.walk.field(name);
            self.walk.visit(part, v)
        }
    }

    /// The compounds whose elements are numbered (`serialize_element` or
    /// `serialize_field` without a name).
    macro_rules! numbered {
        ($($trait:ident :: $method:ident),*) => {$(
            impl ser::$trait for Compound<'_> {
                type Ok = ();
                type Error = Found;
                fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
                    self.element(v)
                }
                fn end(self) -> Result<(), Found> {
                    Ok(())
                }
            }
        )*};
    }
    numbered!(
        SerializeSeq::serialize_element,
        SerializeTuple::serialize_element,
        SerializeTupleStruct::serialize_field,
        SerializeTupleVariant::serialize_field
    );

    /// The compounds whose fields are named.
    macro_rules! named {
        ($($trait:ident),*) => {$(
            impl ser::$trait for Compound<'_> {
                type Ok = ();
                type Error = Found;
                fn serialize_field<T: Serialize + ?Sized>(
                    &mut self,
                    name: &'static str,
                    v: &T,
                ) -> Result<(), Found> {
                    self.named(name, v)
                }
                fn end(self) -> Result<(), Found> {
                    Ok(())
                }
            }
        )*};
    }
    named!(SerializeStruct, SerializeStructVariant);

    impl ser::SerializeMap for Compound<'_> {
        type Ok = ();
        type Error = Found;
        fn serialize_key<T: Serialize + ?Sized>(&mut self, _: &T) -> Result<(), Found> {
            Ok(())
        }
        fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Found> {
            self.element(v)
        }
        fn end(self) -> Result<(), Found> {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        a: [f64; 2],
        b: Option<f64>,
    }

    #[derive(Serialize)]
    struct Outer {
        n: u32,
        inner: Inner,
        list: Vec<Inner>,
    }

    #[test]
    fn the_first_non_finite_number_is_named_by_its_path() {
        let ok = Outer {
            n: 1,
            inner: Inner {
                a: [1.0, 2.0],
                b: None,
            },
            list: vec![],
        };
        assert_eq!(first_non_finite(&ok), None);
        let bad = Outer {
            n: 1,
            inner: Inner {
                a: [1.0, 2.0],
                b: Some(3.0),
            },
            list: vec![
                Inner {
                    a: [0.0, 0.0],
                    b: None,
                },
                Inner {
                    a: [0.0, f64::NAN],
                    b: None,
                },
            ],
        };
        assert_eq!(
            first_non_finite(&bad).as_deref(),
            Some("list[1].a[1] = NaN")
        );
        let inf = Inner {
            a: [0.0, 0.0],
            b: Some(f64::NEG_INFINITY),
        };
        assert_eq!(first_non_finite(&inf).as_deref(), Some("b = -inf"));
    }

    #[test]
    fn the_shape_of_a_type_tells_its_fields_sizes_and_variants_apart() {
        #[derive(Deserialize)]
        #[allow(dead_code)]
        struct A {
            x: [f64; 3],
            s: crate::state::State,
        }
        #[derive(Deserialize)]
        #[allow(dead_code)]
        struct B {
            x: [f64; 4],
            s: crate::state::State,
        }
        let a = trace_shape::<A>().expect("trace A");
        let b = trace_shape::<B>().expect("trace B");
        assert_ne!(format!("{a:?}"), format!("{b:?}"));
        assert_eq!(
            format!("{a:?}"),
            format!("{:?}", trace_shape::<A>().unwrap())
        );
        // Every variant of the nested enum is known.
        assert!(format!("{a:?}").contains("StepCanceled"));
    }
}
