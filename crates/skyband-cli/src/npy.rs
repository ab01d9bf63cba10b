//! NumPy's `.npy` format, version 1.0, for a C-ordered float32 matrix
//! (NEP 1, "A simple file format for NumPy arrays"): the magic string, the
//! version, a little-endian header length, a Python-literal header padded
//! with spaces to a multiple of 64 bytes and ending in a newline, then the
//! data as little-endian `<f4`.

/// The bytes of a `.npy` file holding `data` (row-major) of shape
/// `(rows, columns)`.
pub fn f32_matrix(rows: usize, columns: usize, data: &[f32]) -> Vec<u8> {
    assert_eq!(rows * columns, data.len(), "shape and data agree");
    /// The magic string and format version 1.0.
    const MAGIC: &[u8] = b"\x93NUMPY\x01\x00";
    /// The header (with magic, version and length) is padded to this.
    const ALIGN: usize = 64;
    let mut header =
        format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({rows}, {columns}), }}");
    let unpadded = MAGIC.len() + 2 + header.len() + 1;
    header.push_str(&" ".repeat((ALIGN - unpadded % ALIGN) % ALIGN));
    header.push('\n');
    let mut out = Vec::with_capacity(MAGIC.len() + 2 + header.len() + 4 * data.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for x in data {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_aligned_and_data_follows() {
        let bytes = f32_matrix(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.5]);
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
        assert!(header.contains("'shape': (2, 3)"), "{header}");
        assert!(header.ends_with('\n'));
        let last = &bytes[bytes.len() - 4..];
        assert_eq!(f32::from_le_bytes(last.try_into().unwrap()), 6.5);
        assert_eq!(bytes.len(), 10 + header_len + 24);
    }
}
