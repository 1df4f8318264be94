//! Reading back the files a run keeps its finished work in (points files, shard files), with a
//! bound on their size: such a file is read whole, and a path that is not one (a link to
//! `/dev/zero` or `/dev/full`, a wrong path to a large file) was read until memory ran out
//! (24 GB, then the kernel killed the process).

use std::io::{Error, ErrorKind, Read};
use std::path::Path;

/// The largest kept file read back [bytes]. The largest grid (10^6 points, about 600 bytes a
/// record) and the largest batch (a 256 MiB starts file, about 3 million starts at about 300
/// bytes a record) keep under 1 GiB.
pub const MAX_KEPT_BYTES: u64 = 4 << 30;

/// The whole of `path`, or an error if it holds more than [`MAX_KEPT_BYTES`] (read no further).
pub fn read_kept(path: &Path) -> std::io::Result<Vec<u8>> {
    read_at_most(path, MAX_KEPT_BYTES)
}

/// The whole of `path`, or an error if it holds more than `max` bytes.
pub fn read_at_most(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(max + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(Error::new(
            ErrorKind::InvalidData,
            format!(
                "more than {} MiB: not a file of finished work this tool wrote (give a fresh --out, or remove it)",
                max >> 20
            ),
        ));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::read_at_most;

    #[test]
    fn a_file_above_the_bound_is_refused_and_one_at_it_read() {
        let path = std::env::temp_dir().join(format!("walker-bounded-{}", std::process::id()));
        std::fs::write(&path, [b'x'; 10]).unwrap();
        assert_eq!(read_at_most(&path, 10).unwrap().len(), 10);
        let e = read_at_most(&path, 9).unwrap_err();
        assert!(e.to_string().contains("not a file of finished work"), "{e}");
        let _ = std::fs::remove_file(&path);
        // An endless device is refused at the bound, not read on.
        #[cfg(unix)]
        assert!(read_at_most(std::path::Path::new("/dev/zero"), 1 << 20).is_err());
    }
}
