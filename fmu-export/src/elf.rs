//! Reads the symbol versions an ELF shared library needs (`.gnu.version_r`),
//! to tell which glibc it requires (what `objdump -T` shows as `GLIBC_2.x`).

/// The version names (e.g. `GLIBC_2.17`) the library requires, per needed
/// file (e.g. `libc.so.6`), as `(file, version)` pairs.
pub fn needed_versions(data: &[u8]) -> Result<Vec<(String, String)>, String> {
    if data.len() < 64 || &data[..4] != b"\x7fELF" {
        return Err("not an ELF file".into());
    }
    if data[4] != 2 || data[5] != 1 {
        return Err("only 64-bit little-endian ELF is read".into());
    }
    let u16_at = |o: usize| -> Result<u16, String> {
        data.get(o..o + 2)
            .map(|b| u16::from_le_bytes([b[0], b[1]]))
            .ok_or_else(|| format!("truncated at {o}"))
    };
    let u32_at = |o: usize| -> Result<u32, String> {
        data.get(o..o + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| format!("truncated at {o}"))
    };
    let u64_at = |o: usize| -> Result<u64, String> {
        data.get(o..o + 8)
            .map(|b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
            .ok_or_else(|| format!("truncated at {o}"))
    };
    let shoff = u64_at(0x28)? as usize;
    let shentsize = u16_at(0x3a)? as usize;
    let shnum = u16_at(0x3c)? as usize;
    let section = |i: usize| -> Result<(u32, usize, usize, u32, u32), String> {
        let b = shoff + i * shentsize;
        // (type, offset, size, link, info)
        Ok((
            u32_at(b + 4)?,
            u64_at(b + 0x18)? as usize,
            u64_at(b + 0x20)? as usize,
            u32_at(b + 0x28)?,
            u32_at(b + 0x2c)?,
        ))
    };
    const SHT_GNU_VERNEED: u32 = 0x6fff_fffe;
    let mut out = Vec::new();
    for i in 0..shnum {
        let (ty, off, _size, link, count) = section(i)?;
        if ty != SHT_GNU_VERNEED {
            continue;
        }
        let (_, str_off, str_size, _, _) = section(link as usize)?;
        let string = |o: u32| -> Result<String, String> {
            let start = str_off + o as usize;
            let end = str_off + str_size;
            let bytes = data.get(start..end).ok_or("string table out of range")?;
            let len = bytes.iter().position(|b| *b == 0).unwrap_or(bytes.len());
            Ok(String::from_utf8_lossy(&bytes[..len]).into_owned())
        };
        let mut entry = off;
        for _ in 0..count {
            let cnt = u16_at(entry + 2)?;
            let file = string(u32_at(entry + 4)?)?;
            let mut aux = entry + u32_at(entry + 8)? as usize;
            for _ in 0..cnt {
                out.push((file.clone(), string(u32_at(aux + 8)?)?));
                let next = u32_at(aux + 12)? as usize;
                if next == 0 {
                    break;
                }
                aux += next;
            }
            let next = u32_at(entry + 12)? as usize;
            if next == 0 {
                break;
            }
            entry += next;
        }
    }
    Ok(out)
}

/// Parses `GLIBC_2.17` into `(2, 17)`.
pub fn glibc_version(name: &str) -> Option<(u32, u32)> {
    let v = name.strip_prefix("GLIBC_")?;
    let mut it = v.split('.');
    let major = it.next()?.parse().ok()?;
    let minor = it.next().unwrap_or("0").parse().ok()?;
    Some((major, minor))
}

/// The highest `GLIBC_x.y` the library needs, if any.
pub fn max_glibc(data: &[u8]) -> Result<Option<(u32, u32)>, String> {
    Ok(needed_versions(data)?
        .iter()
        .filter_map(|(_, v)| glibc_version(v))
        .max())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_version_names() {
        assert_eq!(glibc_version("GLIBC_2.17"), Some((2, 17)));
        assert_eq!(glibc_version("GLIBC_2.2.5"), Some((2, 2)));
        assert_eq!(glibc_version("GCC_3.0"), None);
        assert!((2, 34) > (2, 17) && (2, 3) < (2, 17));
    }

    #[test]
    fn reads_the_glibc_needs_of_this_test_binary() {
        // The test executable itself links glibc dynamically; its needs must
        // include some GLIBC_2.x and a libc file name.
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        let needs = needed_versions(&exe).unwrap();
        assert!(
            needs
                .iter()
                .any(|(f, v)| f.starts_with("libc.so") && v.starts_with("GLIBC_2.")),
            "{needs:?}"
        );
        assert!(max_glibc(&exe).unwrap().is_some());
        assert!(needed_versions(
            b"not an elf file at all, just some text padding to 64 bytes........"
        )
        .is_err());
    }
}
