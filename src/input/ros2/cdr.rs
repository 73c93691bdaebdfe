//! CDR (OMG Common Data Representation, XCDR1 as ROS 2 writes it): the few primitives the
//! ROS 2 messages read here are made of.
//!
//! A serialized message starts with a 4-byte encapsulation header (`00 01` little-endian,
//! `00 00` big-endian, then two option bytes); every primitive is aligned to its own size,
//! counted from the end of that header. Strings are a `u32` length that counts the trailing
//! NUL, then the bytes; sequences are a `u32` count, then the elements.
//!
//! Every length is bounded by the bytes that remain before anything is allocated, so a huge
//! length in a corrupt message is an error, never an allocation or a panic.

use std::fmt;

/// What is wrong with a serialized message, and at which byte.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CdrError {
    /// Byte offset in the message (encapsulation header included).
    pub offset: usize,
    /// What is wrong, in words.
    pub message: String,
}

impl fmt::Display for CdrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at byte {})", self.message, self.offset)
    }
}

impl std::error::Error for CdrError {}

/// Reads CDR primitives from one message.
#[derive(Debug, Clone)]
pub struct CdrReader<'a> {
    bytes: &'a [u8],
    /// Offset in `bytes`; alignment counts from [`HEADER_LEN`].
    at: usize,
    little: bool,
}

/// The encapsulation header's length.
pub const HEADER_LEN: usize = 4;

impl<'a> CdrReader<'a> {
    /// A reader over a whole serialized message, header included.
    ///
    /// # Errors
    /// A message shorter than its header, or an encapsulation other than plain CDR.
    pub fn new(bytes: &'a [u8]) -> Result<Self, CdrError> {
        let (Some(&a), Some(&b)) = (bytes.first(), bytes.get(1)) else {
            return Err(CdrError {
                offset: 0,
                message: format!("{} bytes, shorter than the 4-byte CDR header", bytes.len()),
            });
        };
        if bytes.len() < HEADER_LEN {
            return Err(CdrError {
                offset: 0,
                message: format!("{} bytes, shorter than the 4-byte CDR header", bytes.len()),
            });
        }
        let little = match (a, b) {
            (0, 1) => true,
            (0, 0) => false,
            _ => {
                return Err(CdrError {
                    offset: 0,
                    message: format!(
                        "encapsulation {a:02x} {b:02x} is not plain CDR (00 00 or 00 01)"
                    ),
                });
            }
        };
        Ok(Self {
            bytes,
            at: HEADER_LEN,
            little,
        })
    }

    /// The bytes not read yet.
    #[must_use]
    pub fn remaining(&self) -> usize {
        self.bytes.len().saturating_sub(self.at)
    }

    fn error(&self, message: String) -> CdrError {
        CdrError {
            offset: self.at,
            message,
        }
    }

    fn align(&mut self, size: usize) -> Result<(), CdrError> {
        let rel = self.at - HEADER_LEN;
        let pad = (size - rel % size) % size;
        if pad > self.remaining() {
            return Err(self.error("the message ends inside padding".into()));
        }
        self.at += pad;
        Ok(())
    }

    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], CdrError> {
        self.align(N)?;
        let Some(slice) = self.bytes.get(self.at..self.at + N) else {
            return Err(self.error(format!("the message ends inside {what}")));
        };
        let mut out = [0u8; N];
        out.copy_from_slice(slice);
        if !self.little {
            out.reverse();
        }
        self.at += N;
        Ok(out)
    }

    /// A `uint32`.
    ///
    /// # Errors
    /// The message ends first.
    pub fn u32(&mut self, what: &str) -> Result<u32, CdrError> {
        self.take::<4>(what).map(u32::from_le_bytes)
    }

    /// An `int32`.
    ///
    /// # Errors
    /// The message ends first.
    pub fn i32(&mut self, what: &str) -> Result<i32, CdrError> {
        self.take::<4>(what).map(i32::from_le_bytes)
    }

    /// A `float64`.
    ///
    /// # Errors
    /// The message ends first.
    pub fn f64(&mut self, what: &str) -> Result<f64, CdrError> {
        self.take::<8>(what).map(f64::from_le_bytes)
    }

    /// `n` raw bytes (`uint8[n]`), unaligned.
    ///
    /// # Errors
    /// The message ends first.
    pub fn bytes(&mut self, n: usize, what: &str) -> Result<&'a [u8], CdrError> {
        let Some(slice) = self.bytes.get(self.at..self.at.saturating_add(n)) else {
            return Err(self.error(format!(
                "{what} needs {n} bytes; {} remain",
                self.remaining()
            )));
        };
        self.at += n;
        Ok(slice)
    }

    /// A sequence's element count, checked against the bytes left (`min_size` bytes per element
    /// at least).
    ///
    /// # Errors
    /// The message ends first, or the count could not fit in what remains.
    pub fn count(&mut self, min_size: usize, what: &str) -> Result<usize, CdrError> {
        let n = self.u32(what)?;
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        if n.saturating_mul(min_size.max(1)) > self.remaining() {
            return Err(self.error(format!(
                "{what} claims {n} elements; only {} bytes remain",
                self.remaining()
            )));
        }
        Ok(n)
    }

    /// A string, without its trailing NUL, borrowed from the message.
    ///
    /// # Errors
    /// The message ends first, the length is 0 (no NUL) or the bytes are not UTF-8.
    pub fn str(&mut self, what: &str) -> Result<&'a str, CdrError> {
        let n = self.count(1, what)?;
        let start = self.at;
        let raw = self.bytes(n, what)?;
        let Some((&0, text)) = raw.split_last() else {
            return Err(CdrError {
                offset: start,
                message: format!("{what} does not end in a NUL byte"),
            });
        };
        std::str::from_utf8(text).map_err(|_| CdrError {
            offset: start,
            message: format!("{what} is not UTF-8"),
        })
    }

    /// A `float64[]`'s length, checked against the bytes left before and after its padding
    /// (before, so that a huge count says so), with the reader at its first number.
    fn f64_seq_len(&mut self, what: &str) -> Result<usize, CdrError> {
        let n = self.u32(what)?;
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        let fits = |r: &Self| n.saturating_mul(8) <= r.remaining();
        if fits(self) && n > 0 {
            self.align(8)?;
        }
        if !fits(self) {
            return Err(self.error(format!(
                "{what} claims {n} numbers; only {} bytes remain",
                self.remaining()
            )));
        }
        Ok(n)
    }

    /// A `float64[]` appended to `out`.
    ///
    /// # Errors
    /// The message ends first.
    pub fn f64_seq_into(&mut self, out: &mut Vec<f64>, what: &str) -> Result<(), CdrError> {
        let n = self.f64_seq_len(what)?;
        out.reserve(n);
        for _ in 0..n {
            out.push(self.f64(what)?);
        }
        Ok(())
    }

    /// Skips a `float64[]`.
    ///
    /// # Errors
    /// The message ends first.
    pub fn skip_f64_seq(&mut self, what: &str) -> Result<(), CdrError> {
        let n = self.f64_seq_len(what)?;
        self.at += n * 8;
        Ok(())
    }

    /// A `float64[]`.
    ///
    /// # Errors
    /// The message ends first.
    pub fn f64_seq(&mut self, what: &str) -> Result<Vec<f64>, CdrError> {
        let mut out = Vec::new();
        self.f64_seq_into(&mut out, what)?;
        Ok(out)
    }
}

/// Writes CDR, little-endian, with its encapsulation header.
#[derive(Debug, Clone)]
pub struct CdrWriter {
    bytes: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    /// An empty little-endian message (its header written).
    #[must_use]
    pub fn new() -> Self {
        Self {
            bytes: vec![0, 1, 0, 0],
        }
    }

    fn align(&mut self, size: usize) {
        while !(self.bytes.len() - HEADER_LEN).is_multiple_of(size) {
            self.bytes.push(0);
        }
    }

    /// A `uint32`.
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A sequence's length.
    pub fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }

    /// A string (its NUL added).
    pub fn str(&mut self, s: &str) {
        self.len(s.len() + 1);
        self.bytes.extend_from_slice(s.as_bytes());
        self.bytes.push(0);
    }

    /// A `float64[]`.
    pub fn f64_seq(&mut self, values: &[f64]) {
        self.len(values.len());
        for &v in values {
            self.f64(v);
        }
    }

    /// The message.
    #[must_use]
    pub fn finish(self) -> Vec<u8> {
        self.bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_are_aligned_from_the_end_of_the_header() {
        // A u32 (4 bytes), then an f64 aligned to 8: 4 bytes of padding after the u32.
        let mut w = CdrWriter::new();
        w.u32(7);
        w.f64(1.5);
        let bytes = w.finish();
        assert_eq!(bytes.len(), 4 + 4 + 4 + 8);
        assert_eq!(&bytes[4..8], &[7, 0, 0, 0]);
        assert_eq!(&bytes[12..20], &1.5f64.to_le_bytes());
        let mut r = CdrReader::new(&bytes).unwrap();
        assert_eq!(r.u32("a").unwrap(), 7);
        assert_eq!(r.f64("b").unwrap(), 1.5);
        assert_eq!(r.remaining(), 0);
    }

    #[test]
    fn a_string_counts_its_nul() {
        let bytes = [0, 1, 0, 0, 3, 0, 0, 0, b'a', b'b', 0];
        let mut r = CdrReader::new(&bytes).unwrap();
        assert_eq!(r.str("name").unwrap(), "ab");
    }

    #[test]
    fn big_endian_is_read() {
        let bytes = [0, 0, 0, 0, 0, 0, 1, 2];
        let mut r = CdrReader::new(&bytes).unwrap();
        assert_eq!(r.u32("n").unwrap(), 258);
    }

    #[test]
    fn a_huge_length_is_an_error_not_an_allocation() {
        let bytes = [0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 1, 2];
        let e = CdrReader::new(&bytes).unwrap().str("name").unwrap_err();
        assert!(e.message.contains("4294967295") && e.message.contains("2 bytes remain"));
        let e = CdrReader::new(&bytes)
            .unwrap()
            .f64_seq("position")
            .unwrap_err();
        assert!(e.message.contains("position claims 4294967295"), "{e}");
    }

    #[test]
    fn truncated_and_foreign_messages_are_errors() {
        assert!(CdrReader::new(&[0, 1]).is_err());
        assert!(CdrReader::new(&[0, 7, 0, 0]).is_err());
        let mut r = CdrReader::new(&[0, 1, 0, 0, 1, 2]).unwrap();
        assert!(
            r.u32("sec")
                .unwrap_err()
                .message
                .contains("ends inside sec")
        );
        // A string without its NUL.
        let bytes = [0, 1, 0, 0, 1, 0, 0, 0, b'a'];
        assert!(CdrReader::new(&bytes).unwrap().str("s").is_err());
    }
}
