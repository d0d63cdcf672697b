//! Decoding `fmuResourceLocation`.
//!
//! FMI 2.0 passes the resources folder as a URI. Masters differ: FMI Library
//! passes `file:///…/resources` without a trailing slash, fmusim with one,
//! some pass `file:/…`, `file://localhost/…`, a plain path, `""` or NULL.
//! Paths are percent-encoded (spaces, non-ASCII bytes as UTF-8).

use std::path::PathBuf;

/// Decodes a resource location into a filesystem path. Returns `Err` with a
/// reason for what cannot be a local folder (another host, a scheme other
/// than `file`, broken percent-encoding). An empty location gives `Ok(None)`.
pub fn decode_resource_location(location: &str) -> Result<Option<PathBuf>, String> {
    let loc = location.trim();
    if loc.is_empty() {
        return Ok(None);
    }
    let path_part = if let Some(rest) = strip_prefix_ignore_case(loc, "file:") {
        if let Some(after) = rest.strip_prefix("//") {
            // file://authority/path
            let (authority, path) = match after.find('/') {
                Some(i) => (&after[..i], &after[i..]),
                None => (after, "/"),
            };
            if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
                return Err(format!(
                    "resource location '{location}' names host '{authority}', not a local folder"
                ));
            }
            path
        } else {
            rest
        }
    } else if loc.contains("://") {
        return Err(format!("resource location '{location}' is not a file: URI"));
    } else {
        // A plain path (some masters pass one): taken as is, not decoded.
        return Ok(Some(trim_trailing_slash(PathBuf::from(loc))));
    };
    if !path_part.starts_with('/') {
        return Err(format!(
            "resource location '{location}' has a relative path"
        ));
    }
    let bytes =
        percent_decode(path_part).map_err(|e| format!("resource location '{location}': {e}"))?;
    Ok(Some(trim_trailing_slash(bytes_to_path(bytes))))
}

fn strip_prefix_ignore_case<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    if s.len() >= prefix.len() && s[..prefix.len()].eq_ignore_ascii_case(prefix) {
        Some(&s[prefix.len()..])
    } else {
        None
    }
}

fn trim_trailing_slash(p: PathBuf) -> PathBuf {
    let s = p.to_string_lossy();
    if s.len() > 1 && s.ends_with('/') {
        PathBuf::from(s.trim_end_matches('/'))
    } else {
        p
    }
}

fn percent_decode(s: &str) -> Result<Vec<u8>, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b
                .get(i + 1..i + 3)
                .ok_or_else(|| format!("truncated percent-escape at byte {i}"))?;
            let h = std::str::from_utf8(hex)
                .ok()
                .and_then(|h| u8::from_str_radix(h, 16).ok());
            out.push(h.ok_or_else(|| {
                format!(
                    "invalid percent-escape '%{}' at byte {i}",
                    String::from_utf8_lossy(hex)
                )
            })?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Ok(out)
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>) -> PathBuf {
    use std::os::unix::ffi::OsStringExt;
    PathBuf::from(std::ffi::OsString::from_vec(bytes))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>) -> PathBuf {
    // file:///C:/a/b decodes to "/C:/a/b": drop the slash before a drive letter.
    let s = String::from_utf8_lossy(&bytes).into_owned();
    let b = s.as_bytes();
    if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':' {
        return PathBuf::from(&s[1..]);
    }
    PathBuf::from(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dec(s: &str) -> Option<PathBuf> {
        decode_resource_location(s).unwrap()
    }

    #[test]
    fn accepts_every_spelling_masters_use() {
        let want = Some(PathBuf::from("/tmp/fmu/resources"));
        assert_eq!(dec("file:///tmp/fmu/resources"), want);
        assert_eq!(dec("file:///tmp/fmu/resources/"), want);
        assert_eq!(dec("file:/tmp/fmu/resources"), want);
        assert_eq!(dec("file://localhost/tmp/fmu/resources"), want);
        assert_eq!(dec("FILE:///tmp/fmu/resources"), want);
        assert_eq!(dec("/tmp/fmu/resources/"), want);
        assert_eq!(dec(""), None);
    }

    #[test]
    fn decodes_percent_escapes_and_utf8() {
        assert_eq!(
            dec("file:///tmp/my%20fmu/r%C3%A9sources"),
            Some(PathBuf::from("/tmp/my fmu/résources"))
        );
    }

    #[test]
    fn rejects_what_is_not_a_local_folder() {
        assert!(decode_resource_location("file://server/share/resources").is_err());
        assert!(decode_resource_location("http://example.org/resources").is_err());
        assert!(decode_resource_location("file:///tmp/bad%2").is_err());
        assert!(decode_resource_location("file:///tmp/bad%zz").is_err());
        assert!(decode_resource_location("file:relative/path").is_err());
    }
}
