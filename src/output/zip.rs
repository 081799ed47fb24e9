//! A zip archive writer (deflate), enough for an FMU: files with their paths, no
//! directories, no timestamps (1980-01-01, so the same inputs give the same bytes), no zip64
//! (every file and the archive under 4 GiB).

use crate::base::error::RigError;
use std::io::Write;

/// Builds an archive in memory.
#[derive(Default)]
pub struct Zip {
    bytes: Vec<u8>,
    central: Vec<u8>,
    entries: u16,
}

/// DOS date of 1980-01-01, time 00:00.
const DOS_DATE: u16 = (1 << 5) | 1;

impl Zip {
    /// Adds a file (`/`-separated path inside the archive), deflated; files with unix
    /// permission bits `mode` (e.g. 0o755 for a library).
    pub fn add(&mut self, path: &str, data: &[u8], mode: u32) -> Result<(), RigError> {
        let too_big =
            || RigError::other(format!("zip: {path}: too large for an archive without zip64"));
        let mut enc =
            flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::default());
        enc.write_all(data).map_err(|e| RigError::other(format!("zip: {path}: {e}")))?;
        let packed = enc.finish().map_err(|e| RigError::other(format!("zip: {path}: {e}")))?;
        let crc = crc32fast::hash(data);
        let (size, csize) = (
            u32::try_from(data.len()).map_err(|_| too_big())?,
            u32::try_from(packed.len()).map_err(|_| too_big())?,
        );
        let offset = u32::try_from(self.bytes.len()).map_err(|_| too_big())?;
        let name = path.as_bytes();
        // Local file header.
        let mut h = Vec::new();
        h.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        h.extend_from_slice(&20u16.to_le_bytes()); // version needed
        h.extend_from_slice(&0x0800u16.to_le_bytes()); // UTF-8 names
        h.extend_from_slice(&8u16.to_le_bytes()); // deflate
        h.extend_from_slice(&0u16.to_le_bytes()); // time
        h.extend_from_slice(&DOS_DATE.to_le_bytes());
        h.extend_from_slice(&crc.to_le_bytes());
        h.extend_from_slice(&csize.to_le_bytes());
        h.extend_from_slice(&size.to_le_bytes());
        h.extend_from_slice(&(name.len() as u16).to_le_bytes());
        h.extend_from_slice(&0u16.to_le_bytes());
        h.extend_from_slice(name);
        self.bytes.extend_from_slice(&h);
        self.bytes.extend_from_slice(&packed);
        // Central directory entry.
        let c = &mut self.central;
        c.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        c.extend_from_slice(&((3u16 << 8) | 20).to_le_bytes()); // made by: unix, 2.0
        c.extend_from_slice(&20u16.to_le_bytes());
        c.extend_from_slice(&0x0800u16.to_le_bytes());
        c.extend_from_slice(&8u16.to_le_bytes());
        c.extend_from_slice(&0u16.to_le_bytes());
        c.extend_from_slice(&DOS_DATE.to_le_bytes());
        c.extend_from_slice(&crc.to_le_bytes());
        c.extend_from_slice(&csize.to_le_bytes());
        c.extend_from_slice(&size.to_le_bytes());
        c.extend_from_slice(&(name.len() as u16).to_le_bytes());
        c.extend_from_slice(&0u16.to_le_bytes()); // extra
        c.extend_from_slice(&0u16.to_le_bytes()); // comment
        c.extend_from_slice(&0u16.to_le_bytes()); // disk
        c.extend_from_slice(&0u16.to_le_bytes()); // internal attributes
        c.extend_from_slice(&((0o100000 | mode) << 16).to_le_bytes()); // regular file, mode
        c.extend_from_slice(&offset.to_le_bytes());
        c.extend_from_slice(name);
        self.entries = self.entries.checked_add(1).ok_or_else(too_big)?;
        Ok(())
    }

    /// The archive's bytes.
    pub fn finish(mut self) -> Vec<u8> {
        let offset = self.bytes.len() as u32;
        let size = self.central.len() as u32;
        self.bytes.extend_from_slice(&self.central);
        let e = &mut self.bytes;
        e.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
        e.extend_from_slice(&0u16.to_le_bytes());
        e.extend_from_slice(&0u16.to_le_bytes());
        e.extend_from_slice(&self.entries.to_le_bytes());
        e.extend_from_slice(&self.entries.to_le_bytes());
        e.extend_from_slice(&size.to_le_bytes());
        e.extend_from_slice(&offset.to_le_bytes());
        e.extend_from_slice(&0u16.to_le_bytes());
        self.bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `unzip` (Info-ZIP, when installed) lists and tests the archive and gets the bytes back.
    #[test]
    fn unzip_reads_it_back() {
        let mut z = Zip::default();
        let big: Vec<u8> = (0..100_000u32).map(|i| (i % 251) as u8).collect();
        z.add("a/b.txt", b"hello\n", 0o644).unwrap();
        z.add("big.bin", &big, 0o755).unwrap();
        let bytes = z.finish();
        let dir = std::env::temp_dir().join(format!("gyro-rig-zip-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("t.zip");
        std::fs::write(&file, &bytes).unwrap();
        let Ok(out) = std::process::Command::new("unzip")
            .arg("-o")
            .arg("-q")
            .arg(&file)
            .arg("-d")
            .arg(&dir)
            .output()
        else {
            // No unzip here: the FMU tests read these archives with Python's zipfile instead.
            return;
        };
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(std::fs::read(dir.join("a/b.txt")).unwrap(), b"hello\n");
        assert_eq!(std::fs::read(dir.join("big.bin")).unwrap(), big);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
