//! Reads the export and import tables of a Windows PE32+ DLL, so that a
//! `binaries/win64` binary can be checked on a machine that cannot load it.

/// Exported function names and imported DLL names of a PE32+ image.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct PeTables {
    /// Names in the export directory.
    pub exports: Vec<String>,
    /// DLLs named in the import directory, as spelled there.
    pub imports: Vec<String>,
}

/// DLLs that every Windows installation has (the system's own; no runtime
/// that a user would have to install). Compared case-insensitively;
/// `api-ms-win-*` API sets are system DLLs too.
pub const SYSTEM_DLLS: &[&str] = &[
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "userenv.dll",
    "ws2_32.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "user32.dll",
    "shell32.dll",
    "ole32.dll",
    "secur32.dll",
    "crypt32.dll",
];

/// Whether `dll` is a Windows system DLL.
pub fn is_system_dll(dll: &str) -> bool {
    let d = dll.to_ascii_lowercase();
    d.starts_with("api-ms-win-") || SYSTEM_DLLS.contains(&d.as_str())
}

struct Image<'a> {
    data: &'a [u8],
    /// (virtual address, virtual size, raw offset, raw size)
    sections: Vec<(u32, u32, u32, u32)>,
}

impl Image<'_> {
    fn u16(&self, o: usize) -> Result<u16, String> {
        self.data
            .get(o..o + 2)
            .map(|b| u16::from_le_bytes([b[0], b[1]]))
            .ok_or_else(|| format!("truncated at {o}"))
    }
    fn u32(&self, o: usize) -> Result<u32, String> {
        self.data
            .get(o..o + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| format!("truncated at {o}"))
    }
    /// File offset of a relative virtual address.
    fn offset(&self, rva: u32) -> Result<usize, String> {
        for &(va, vsize, raw, rsize) in &self.sections {
            if rva >= va && rva < va + vsize.max(rsize) {
                return Ok((rva - va + raw) as usize);
            }
        }
        Err(format!("RVA {rva:#x} is in no section"))
    }
    fn cstr(&self, rva: u32) -> Result<String, String> {
        let o = self.offset(rva)?;
        let rest = self.data.get(o..).ok_or("string out of range")?;
        let n = rest
            .iter()
            .position(|b| *b == 0)
            .ok_or("unterminated string")?;
        Ok(String::from_utf8_lossy(&rest[..n]).into_owned())
    }
}

/// Parses the export and import tables.
pub fn tables(data: &[u8]) -> Result<PeTables, String> {
    if data.len() < 0x40 || &data[..2] != b"MZ" {
        return Err("not a PE file (no MZ header)".into());
    }
    let mut img = Image {
        data,
        sections: Vec::new(),
    };
    let pe = img.u32(0x3c)? as usize;
    if data.get(pe..pe + 4) != Some(b"PE\0\0") {
        return Err("not a PE file (no PE signature)".into());
    }
    let coff = pe + 4;
    let machine = img.u16(coff)?;
    if machine != 0x8664 {
        return Err(format!("machine {machine:#x} is not x86-64"));
    }
    let n_sections = img.u16(coff + 2)? as usize;
    let opt_size = img.u16(coff + 16)? as usize;
    let opt = coff + 20;
    if img.u16(opt)? != 0x20b {
        return Err("not a PE32+ (64-bit) image".into());
    }
    let n_dirs = img.u32(opt + 108)? as usize;
    let dir = |i: usize| -> Result<(u32, u32), String> {
        if i >= n_dirs {
            return Ok((0, 0));
        }
        Ok((img.u32(opt + 112 + 8 * i)?, img.u32(opt + 116 + 8 * i)?))
    };
    let (export_rva, _) = dir(0)?;
    let (import_rva, _) = dir(1)?;
    let sec = opt + opt_size;
    for i in 0..n_sections {
        let s = sec + 40 * i;
        img.sections.push((
            img.u32(s + 12)?,
            img.u32(s + 8)?,
            img.u32(s + 20)?,
            img.u32(s + 16)?,
        ));
    }
    let mut out = PeTables::default();
    if export_rva != 0 {
        let e = img.offset(export_rva)?;
        let n_names = img.u32(e + 24)? as usize;
        let names = img.offset(img.u32(e + 32)?)?;
        for i in 0..n_names {
            out.exports.push(img.cstr(img.u32(names + 4 * i)?)?);
        }
    }
    if import_rva != 0 {
        let mut d = img.offset(import_rva)?;
        loop {
            let name_rva = img.u32(d + 12)?;
            if name_rva == 0 {
                break;
            }
            out.imports.push(img.cstr(name_rva)?);
            d += 20;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn system_dlls() {
        assert!(is_system_dll("KERNEL32.dll") && is_system_dll("api-ms-win-core-synch-l1-2-0.dll"));
        assert!(!is_system_dll("libgcc_s_seh-1.dll") && !is_system_dll("vcruntime140.dll"));
    }

    #[test]
    fn rejects_what_is_not_a_pe_image() {
        assert!(tables(b"not a dll").is_err());
        let mut fake = vec![0u8; 256];
        fake[..2].copy_from_slice(b"MZ");
        fake[0x3c] = 0x80;
        assert!(tables(&fake).is_err(), "no PE signature");
        fake[0x80..0x84].copy_from_slice(b"PE\0\0");
        fake[0x84..0x86].copy_from_slice(&0x14cu16.to_le_bytes());
        assert!(tables(&fake).unwrap_err().contains("x86-64"));
    }
}
