//! glTF buffer URIs: `data:` URIs (base64 or percent-encoded) and percent-decoding.

/// The bytes of a `data:[<mime>][;base64],<data>` URI, or None if it is malformed.
pub(super) fn decode_data_uri(uri: &str) -> Option<Vec<u8>> {
    let rest = uri.strip_prefix("data:")?;
    let (header, data) = rest.split_once(',')?;
    if header.ends_with(";base64") {
        base64(data)
    } else {
        Some(percent_decode_bytes(data))
    }
}

/// The one place a buffer URI is decoded: `%20` → space, once. What comes back
/// is a relative path inside the model's folder (`a/b c.bin`, `/`-separated,
/// `.` segments dropped), or why the URI may not be read: another scheme, an
/// absolute path, a `..` segment, a backslash, a query, a NUL or invalid UTF-8.
pub fn external_path(uri: &str) -> std::result::Result<String, String> {
    if has_scheme(uri) {
        return Err("it names another scheme (only relative file names are read)".into());
    }
    if uri.starts_with('/') || uri.starts_with('\\') {
        return Err("it is an absolute path (only files beside the model are read)".into());
    }
    if uri.contains(['?', '#']) {
        return Err("it has a query or fragment".into());
    }
    let decoded = String::from_utf8(percent_decode_bytes(uri))
        .map_err(|_| "it does not decode to UTF-8 text".to_string())?;
    if decoded.contains(['\\', '\0']) {
        return Err("it holds a backslash or NUL".into());
    }
    if decoded.starts_with('/') || has_scheme(&decoded) {
        return Err("it decodes to an absolute path or another scheme".into());
    }
    let mut segments = Vec::new();
    for segment in decoded.split('/') {
        match segment {
            "" | "." => {}
            ".." => return Err("it leaves the model's folder (\"..\")".into()),
            s => segments.push(s),
        }
    }
    if segments.is_empty() {
        return Err("it names no file".into());
    }
    Ok(segments.join("/"))
}

/// `scheme:` as RFC 3986 spells it (a letter, then letters, digits, `+-.`), or a
/// Windows drive letter (`C:`), which reads the same.
fn has_scheme(uri: &str) -> bool {
    let Some((scheme, _)) = uri.split_once(':') else {
        return false;
    };
    let mut chars = scheme.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
}

fn percent_decode_bytes(s: &str) -> Vec<u8> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while let Some(&b) = bytes.get(i) {
        let hex = bytes
            .get(i + 1..i + 3)
            .filter(|h| h.iter().all(u8::is_ascii_hexdigit))
            .and_then(|h| std::str::from_utf8(h).ok());
        match hex.and_then(|h| u8::from_str_radix(h, 16).ok()) {
            Some(v) if b == b'%' => {
                out.push(v);
                i += 3;
            }
            _ => {
                out.push(b);
                i += 1;
            }
        }
    }
    out
}

/// Standard or URL-safe base64; padding optional, whitespace ignored.
fn base64(s: &str) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(s.len() / 4 * 3 + 3);
    let mut acc = 0u32;
    let mut bits = 0;
    for c in s.bytes() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            c if c.is_ascii_whitespace() => continue,
            _ => return None,
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips_known_values() {
        assert_eq!(base64("aGVsbG8=").as_deref(), Some(&b"hello"[..]));
        assert_eq!(base64("aGVsbG8").as_deref(), Some(&b"hello"[..]));
        assert_eq!(base64("AAEC/w==").as_deref(), Some(&[0u8, 1, 2, 255][..]));
        assert_eq!(base64("a*b"), None);
    }

    #[test]
    fn data_uri_and_percent_decoding() {
        let uri = "data:application/gltf-buffer;base64,AQID";
        assert_eq!(decode_data_uri(uri).as_deref(), Some(&[1u8, 2, 3][..]));
    }

    #[test]
    fn external_paths_are_decoded_once_and_stay_in_the_folder() {
        assert_eq!(external_path("my%20box%2.bin").unwrap(), "my box%2.bin");
        assert_eq!(external_path("100%25.bin").unwrap(), "100%.bin");
        assert_eq!(external_path("./sub//a.bin").unwrap(), "sub/a.bin");
        for bad in [
            "../a.bin",
            "sub/../../a.bin",
            "%2e%2e/a.bin",
            "%2E%2E%2Fetc%2Fpasswd",
            "/etc/passwd",
            "%2Fetc%2Fpasswd",
            "file:///etc/passwd",
            "http://example.com/a.bin",
            "C:/a.bin",
            "..\\a.bin",
            "a%5C..%5Cb",
            "a.bin?x=1",
            "a%00.bin",
            "%ff.bin",
            "",
            ".",
        ] {
            assert!(external_path(bad).is_err(), "{bad:?} must be refused");
        }
    }
}
