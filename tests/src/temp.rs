//! Temporary directories of the tests, removed when the test is done with them.
//!
//! The tests that write files (grids, sweeps, batches) put them under the system's temporary
//! directory. Without a removal at the end, every run of the suite left a few dozen directories
//! behind. A [`TempDir`] removes its directory when it is dropped, unless the thread is
//! unwinding from a failed assertion: a failing test keeps its files to be looked at, in
//! `walker-NAME-PID` under the temporary directory.

use std::ops::Deref;
use std::path::{Path, PathBuf};

/// A fresh, empty directory `walker-NAME-PID` under the system's temporary directory, removed
/// on drop (kept when the test fails). Use it as a [`Path`].
#[derive(Debug)]
pub struct TempDir(PathBuf);

impl TempDir {
    /// The directory for `name` (unique per test in one test binary), emptied and created.
    pub fn new(name: &str) -> Self {
        let d = std::env::temp_dir().join(format!("walker-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("creating {}: {e}", d.display()));
        TempDir(d)
    }
}

impl Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TempDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A temporary file `NAME` with given contents, in a [`TempDir`] of its own that goes with it.
/// Use it as a [`Path`] (the file's).
#[derive(Debug)]
pub struct TempFile {
    path: PathBuf,
    _dir: TempDir,
}

impl TempFile {
    /// The file `name` holding `bytes`, in the directory `walker-file-NAME-PID`.
    pub fn new(name: &str, bytes: &[u8]) -> Self {
        let dir = TempDir::new(&format!("file-{name}"));
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
        TempFile { path, _dir: dir }
    }
}

impl Deref for TempFile {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<Path> for TempFile {
    fn as_ref(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_directory_exists_while_held_and_is_gone_after() {
        let d = TempDir::new("temp-dir-self-test");
        std::fs::write(d.join("f.txt"), "x").unwrap();
        let path = d.to_path_buf();
        assert!(path.join("f.txt").exists());
        drop(d);
        assert!(!path.exists(), "{} left behind", path.display());
        let f = TempFile::new("temp-file-self-test.txt", b"y");
        assert_eq!(std::fs::read(&*f).unwrap(), b"y");
        let dir = f.parent().unwrap().to_path_buf();
        drop(f);
        assert!(!dir.exists(), "{} left behind", dir.display());
    }
}
