//! Helpers for tests that edit serialized FMU states as an attacker would:
//! find the payload, change it, and make the CRC right again (the layout is
//! documented in `fmi2_export::snapshot`).

/// CRC-32 (IEEE), bitwise, so that the tests do not share the layer's code.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 != 0 {
                (c >> 1) ^ 0xEDB8_8320
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// `blob` with its trailing CRC recomputed over everything before it.
pub fn with_crc(mut blob: Vec<u8>) -> Vec<u8> {
    let body = blob.len() - 4;
    let crc = crc32(&blob[..body]);
    blob[body..].copy_from_slice(&crc.to_le_bytes());
    blob
}

/// Offset of the 8-byte layout identity: after the magic, the version and
/// the two length-prefixed strings (model identifier, GUID).
pub fn layout_offset(blob: &[u8]) -> usize {
    let mut at = 8 + 4;
    for _ in 0..2 {
        let n = u16::from_le_bytes([blob[at], blob[at + 1]]) as usize;
        at += 2 + n;
    }
    at
}

/// Offset of the payload (after the layout identity and its length).
pub fn payload_offset(blob: &[u8]) -> usize {
    layout_offset(blob) + 8 + 8
}

/// Every offset in the payload where the little-endian bytes of `value` are.
pub fn find_f64(blob: &[u8], value: f64) -> Vec<usize> {
    let needle = value.to_le_bytes();
    let start = payload_offset(blob);
    (start..blob.len().saturating_sub(12))
        .filter(|&i| blob[i..i + 8] == needle)
        .collect()
}

/// `blob` with the f64 at `at` replaced by `value`, CRC recomputed.
pub fn put_f64(blob: &[u8], at: usize, value: f64) -> Vec<u8> {
    let mut b = blob.to_vec();
    b[at..at + 8].copy_from_slice(&value.to_le_bytes());
    with_crc(b)
}
