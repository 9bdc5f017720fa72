//! A chunked byte reader shared by all the parsers, and the number parsing they use.
//!
//! Files are read in chunks (256 KiB, grown only for a longer line) rather than whole, so that
//! reading a large text mesh needs little memory beyond the mesh itself. The reader hands out
//! whole lines (text formats, with their 1-based numbers) or fixed-size records (binary formats,
//! with their 0-based byte offsets), so every error can say where it is.

use std::io::{self, Read};

const CHUNK: usize = 1 << 18;

/// Chunked reader over any [`Read`].
pub(crate) struct Input<R> {
    reader: R,
    buf: Vec<u8>,
    start: usize,
    end: usize,
    eof: bool,
    /// Absolute offset of `buf[start]`.
    offset: u64,
    /// Number of lines handed out so far.
    line: u64,
}

impl<R: Read> Input<R> {
    /// Wraps `reader`.
    pub fn new(reader: R) -> Self {
        Input {
            reader,
            buf: vec![0; CHUNK],
            start: 0,
            end: 0,
            eof: false,
            offset: 0,
            line: 0,
        }
    }

    /// Reads more data, keeping the unconsumed bytes. Returns `false` at the end of the input.
    fn refill(&mut self) -> io::Result<bool> {
        if self.eof {
            return Ok(false);
        }
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
        if self.end == self.buf.len() {
            let n = self.buf.len() * 2;
            self.buf.resize(n, 0);
        }
        loop {
            match self.reader.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    return Ok(false);
                }
                Ok(n) => {
                    self.end += n;
                    return Ok(true);
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
        }
    }

    /// Byte offset of the next unread byte.
    pub fn offset(&self) -> u64 {
        self.offset
    }

    /// Number of the last line returned by [`Input::next_line`] (0 before the first).
    pub fn line(&self) -> u64 {
        self.line
    }

    /// The next line without its `\n`, `\r\n` or lone `\r` (the line end of old Mac OS
    /// files), with its 1-based number; `None` at the end.
    pub fn next_line(&mut self) -> io::Result<Option<(u64, &[u8])>> {
        Ok(self
            .next_line_range()?
            .map(|(n, lo, hi)| (n, &self.buf[lo..hi])))
    }

    /// As [`Input::next_line`], as a range into the buffer (valid until the next call), so
    /// that callers can skip lines in a loop and borrow only the one they keep.
    pub fn next_line_range(&mut self) -> io::Result<Option<(u64, usize, usize)>> {
        let mut scanned = 0; // bytes after `start` known to hold no line end
        let (lo, hi, skip) = loop {
            if let Some(i) =
                memchr::memchr2(b'\n', b'\r', &self.buf[self.start + scanned..self.end])
            {
                let hi = self.start + scanned + i;
                if self.buf[hi] == b'\n' {
                    break (self.start, hi, 1);
                }
                // `\r`: the start of `\r\n`, or a line end of its own
                if hi + 1 < self.end {
                    let skip = if self.buf[hi + 1] == b'\n' { 2 } else { 1 };
                    break (self.start, hi, skip);
                }
                // the `\r` ends the data read so far: the next byte decides
                scanned = hi - self.start;
                if !self.refill()? {
                    break (self.start, self.start + scanned, 1);
                }
                continue;
            }
            scanned = self.end - self.start;
            if !self.refill()? {
                if self.start == self.end {
                    return Ok(None);
                }
                break (self.start, self.end, 0);
            }
        };
        self.start = hi + skip;
        self.offset += (hi + skip - lo) as u64;
        self.line += 1;
        Ok(Some((self.line, lo, hi)))
    }

    /// The bytes of a range returned by [`Input::next_line_range`].
    pub fn slice(&self, lo: usize, hi: usize) -> &[u8] {
        &self.buf[lo..hi]
    }

    /// The next `n` bytes; `None` (consuming nothing) when fewer remain.
    pub fn take(&mut self, n: usize) -> io::Result<Option<&[u8]>> {
        // The buffer grows only as data arrives (refill doubles a full buffer), so a length
        // announced by a corrupt file cannot make us allocate more than the file holds.
        while self.end - self.start < n {
            if !self.refill()? {
                return Ok(None);
            }
        }
        let lo = self.start;
        self.start += n;
        self.offset += n as u64;
        Ok(Some(&self.buf[lo..lo + n]))
    }

    /// Looks at up to `n` next bytes without consuming them (fewer at the end of the input).
    pub fn peek(&mut self, n: usize) -> io::Result<&[u8]> {
        while self.end - self.start < n && self.refill()? {}
        let hi = self.end.min(self.start + n);
        Ok(&self.buf[self.start..hi])
    }

    /// Counts the remaining bytes, and whether they are all ASCII whitespace, consuming them.
    pub fn drain(&mut self) -> io::Result<(u64, bool)> {
        let mut count = 0u64;
        let mut blank = true;
        loop {
            let chunk = &self.buf[self.start..self.end];
            count += chunk.len() as u64;
            blank &= chunk.iter().all(u8::is_ascii_whitespace);
            self.offset += chunk.len() as u64;
            self.start = self.end;
            if !self.refill()? {
                return Ok((count, blank));
            }
        }
    }
}

/// Whether `b` separates tokens (space, tab, `\r`, vertical tab, form feed).
#[inline]
fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | 0x0b | 0x0c)
}

/// Whitespace-separated tokens of a line.
pub(crate) struct Tokens<'a> {
    rest: &'a [u8],
}

impl<'a> Iterator for Tokens<'a> {
    type Item = &'a [u8];

    #[inline]
    fn next(&mut self) -> Option<&'a [u8]> {
        let start = self.rest.iter().position(|&b| !is_space(b))?;
        let rest = &self.rest[start..];
        let len = rest.iter().position(|&b| is_space(b)).unwrap_or(rest.len());
        let (token, after) = rest.split_at(len);
        self.rest = after;
        Some(token)
    }
}

impl<'a> Tokens<'a> {
    /// What follows the tokens taken so far, leading and trailing whitespace trimmed.
    pub(crate) fn rest(&self) -> &'a [u8] {
        let r = self.rest;
        let lo = r.iter().position(|&b| !is_space(b)).unwrap_or(r.len());
        let hi = r.iter().rposition(|&b| !is_space(b)).map_or(lo, |i| i + 1);
        &r[lo..hi.max(lo)]
    }
}

/// The whitespace-separated tokens of `line`.
pub(crate) fn tokens(line: &[u8]) -> Tokens<'_> {
    Tokens { rest: line }
}

/// Parses a decimal float exactly (correctly rounded). Accepts `nan`/`inf` so that the caller
/// can report them as non-finite coordinates rather than as malformed numbers.
pub(crate) fn parse_f64(token: &[u8]) -> Option<f64> {
    fast_float2::parse::<f64, _>(token).ok()
}

/// Parses an optionally signed decimal integer.
pub(crate) fn parse_i64(token: &[u8]) -> Option<i64> {
    let (neg, digits) = match token {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, token),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut v: i64 = 0;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        v = v * 10 + i64::from(d - b'0');
    }
    Some(if neg { -v } else { v })
}

/// Parses an unsigned decimal integer (no sign).
pub(crate) fn parse_u64(token: &[u8]) -> Option<u64> {
    match token.first() {
        Some(b'-') | Some(b'+') | None => None,
        _ => parse_i64(token).map(|v| v as u64),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_across_chunks_and_line_endings() {
        // Lines longer than a chunk, CRLF endings and a last line without a newline.
        let long = "x".repeat(CHUNK + 17);
        let text = format!("a b\r\n{long}\n\nlast");
        let mut input = Input::new(text.as_bytes());
        let mut got = Vec::new();
        while let Some((n, l)) = input.next_line().unwrap() {
            got.push((n, l.to_vec()));
        }
        assert_eq!(got.len(), 4);
        assert_eq!(got[0], (1, b"a b".to_vec()));
        assert_eq!(got[1].1.len(), CHUNK + 17);
        assert_eq!(got[2], (3, Vec::new()));
        assert_eq!(got[3], (4, b"last".to_vec()));
        assert_eq!(input.offset(), text.len() as u64);
    }

    #[test]
    fn lone_carriage_returns_end_lines_too() {
        // Old Mac OS line ends, a lone `\r` before a CRLF, a CRLF split between the first
        // chunk and the second, and a `\r` as the last byte.
        let pad = "y".repeat(CHUNK - 7);
        let text = format!("a\rb\r\r\n{pad}\r\nc\r");
        assert_eq!(text.as_bytes()[CHUNK - 1], b'\r');
        let mut input = Input::new(text.as_bytes());
        let mut got = Vec::new();
        while let Some((n, l)) = input.next_line().unwrap() {
            got.push((n, l.to_vec()));
        }
        let want: Vec<(u64, Vec<u8>)> = [&b"a"[..], b"b", b"", pad.as_bytes(), b"c"]
            .iter()
            .enumerate()
            .map(|(i, l)| (i as u64 + 1, l.to_vec()))
            .collect();
        assert_eq!(got, want);
        assert_eq!(input.offset(), text.len() as u64);
    }

    #[test]
    fn take_reports_truncation_without_consuming() {
        let data: Vec<u8> = (0..=255u8).cycle().take(CHUNK * 3 + 5).collect();
        let mut input = Input::new(&data[..]);
        assert_eq!(input.take(3).unwrap().unwrap(), &[0, 1, 2]);
        let big = input.take(CHUNK * 2).unwrap().unwrap().to_vec();
        assert_eq!(big[..], data[3..3 + CHUNK * 2]);
        assert!(input.take(CHUNK * 2).unwrap().is_none());
        assert_eq!(input.offset(), (CHUNK * 2 + 3) as u64);
        let (rest, blank) = input.drain().unwrap();
        assert_eq!(rest, (data.len() - CHUNK * 2 - 3) as u64);
        assert!(!blank);
    }

    #[test]
    fn numbers() {
        assert_eq!(parse_i64(b"-12"), Some(-12));
        assert_eq!(parse_i64(b"+7"), Some(7));
        assert_eq!(parse_i64(b"1x"), None);
        assert_eq!(parse_i64(b"-"), None);
        assert_eq!(parse_u64(b"-1"), None);
        assert_eq!(parse_u64(b"4294967296"), Some(4294967296));
        assert_eq!(parse_i64(b"9999999999999999999"), None);
        assert_eq!(parse_f64(b"0.1"), Some(0.1));
        assert_eq!(parse_f64(b"-1e-300"), Some(-1e-300));
        assert_eq!(parse_f64(b"1.5x"), None);
        assert_eq!(parse_f64(b""), None);
        assert!(parse_f64(b"nan").unwrap().is_nan());
        assert_eq!(parse_f64(b"1e400"), Some(f64::INFINITY));
        let tricky = 0.30000000000000004_f64;
        assert_eq!(
            parse_f64(ryu::Buffer::new().format(tricky).as_bytes()),
            Some(tricky)
        );
    }
}
