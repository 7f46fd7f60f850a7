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
//! | 8 | payload length |
//! | payload | bincode (fixed-width integers) of `Snapshot` |
//! | 4 | CRC-32 (IEEE) of every byte before it |

use bincode::Options;
use serde::{Deserialize, Serialize};

use crate::model::Model;
use crate::state::State;

/// Leading bytes of a serialized FMU state.
pub const MAGIC: [u8; 8] = *b"FMI2XST\0";
/// Version of the blob layout and of the snapshot's serde shape.
pub const FORMAT_VERSION: u32 = 1;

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

/// What an `fmi2FMUstate` points to: a tag to recognise foreign pointers,
/// then the snapshot.
#[repr(C)]
pub(crate) struct StateBox<M> {
    /// [`BOX_MAGIC`].
    pub magic: u64,
    /// Identity of the model that made it ([`crate::declaration::model_tag`]).
    pub model_tag: u64,
    /// The state.
    pub snapshot: Snapshot<M>,
}

/// First word of every [`StateBox`].
pub(crate) const BOX_MAGIC: u64 = u64::from_le_bytes(*b"FMI2XBOX");

fn options() -> impl Options {
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .with_little_endian()
}

fn header(identifier: &str, guid: &str, payload_len: usize) -> Vec<u8> {
    let mut h = Vec::with_capacity(32 + identifier.len() + guid.len());
    h.extend_from_slice(&MAGIC);
    h.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    for s in [identifier, guid] {
        h.extend_from_slice(&(s.len() as u16).to_le_bytes());
        h.extend_from_slice(s.as_bytes());
    }
    h.extend_from_slice(&(payload_len as u64).to_le_bytes());
    h
}

/// Serializes `snapshot` of the model `identifier`/`guid` into a blob.
pub(crate) fn serialize<M: Model>(
    snapshot: &Snapshot<M>,
    identifier: &str,
    guid: &str,
) -> Result<Vec<u8>, String> {
    let payload = options()
        .serialize(snapshot)
        .map_err(|e| format!("cannot serialize the model: {e}"))?;
    let mut blob = header(identifier, guid, payload.len());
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
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| {
            format!(
                "truncated blob: {} bytes end inside the {what}",
                self.bytes.len()
            )
        })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u16(&mut self, what: &str) -> Result<u16, String> {
        Ok(u16::from_le_bytes(
            self.take(2, what)?.try_into().expect("2 bytes"),
        ))
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }
    fn text(&mut self, what: &str) -> Result<&'a str, String> {
        let n = self.u16(what)? as usize;
        std::str::from_utf8(self.take(n, what)?).map_err(|_| format!("the {what} is not UTF-8"))
    }
}

/// Checks a blob (magic, version, length, CRC, model identity, in that
/// order) and decodes its snapshot. Every error names the reason.
pub(crate) fn deserialize<M: Model>(
    blob: &[u8],
    identifier: &str,
    guid: &str,
) -> Result<Snapshot<M>, String> {
    let mut r = Reader { bytes: blob, at: 0 };
    if r.take(MAGIC.len(), "magic")? != MAGIC {
        return Err("not a serialized FMU state of fmi2-export (wrong magic)".into());
    }
    let version = r.u32("format version")?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version} is not supported (expected {FORMAT_VERSION})"
        ));
    }
    let blob_identifier = r.text("model identifier")?;
    let blob_guid = r.text("GUID")?;
    let payload_len = r.u64("payload length")?;
    let payload_len =
        usize::try_from(payload_len).map_err(|_| "payload length overflows".to_string())?;
    let payload = r.take(payload_len, "payload")?;
    let body_len = r.at;
    let crc = r.u32("CRC")?;
    if r.at != blob.len() {
        return Err(format!(
            "length mismatch: {} bytes given, the blob has {}",
            blob.len(),
            r.at
        ));
    }
    let actual = crc32fast::hash(&blob[..body_len]);
    if crc != actual {
        return Err(format!(
            "CRC mismatch (stored {crc:08x}, computed {actual:08x}): the blob is corrupted"
        ));
    }
    if blob_identifier != identifier {
        return Err(format!(
            "the state belongs to model `{blob_identifier}`, not `{identifier}`"
        ));
    }
    if blob_guid != guid {
        return Err(format!(
            "the state has GUID {blob_guid}, this FMU has {guid} (another version of the model)"
        ));
    }
    options()
        .with_limit(payload_len as u64)
        .reject_trailing_bytes()
        .deserialize(payload)
        .map_err(|e| format!("cannot decode the state: {e}"))
}
