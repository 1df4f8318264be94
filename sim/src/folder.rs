//! Creating the folders that output files go into, with errors that say what is wrong with the
//! folder: `--out` naming a file was reported as the file inside it, "File exists"; a folder that
//! cannot be created (a read-only parent) as "No such file or directory".

use std::io::{Error, ErrorKind};
use std::path::Path;

/// Creates `dir` and its parents if they do not exist. The error says why not (it is a file, or
/// it cannot be created, with the system's reason); the caller names `dir` with it.
pub fn create(dir: &Path) -> std::io::Result<()> {
    if dir.as_os_str().is_empty() || dir.is_dir() {
        return Ok(());
    }
    if dir.exists() {
        return Err(Error::new(
            ErrorKind::AlreadyExists,
            "exists and is not a folder (the output goes into a folder)",
        ));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::new(e.kind(), format!("cannot create this folder: {e}")))
}

#[cfg(test)]
mod tests {
    use super::create;

    #[test]
    fn a_file_or_an_impossible_folder_is_named_with_the_reason() {
        let base = std::env::temp_dir().join(format!("walker-folder-{}", std::process::id()));
        let nested = base.join("a/b");
        create(&nested).unwrap();
        assert!(nested.is_dir());
        create(&nested).unwrap();
        let file = base.join("file");
        std::fs::write(&file, "x").unwrap();
        let e = create(&file).unwrap_err().to_string();
        assert!(e.contains("exists and is not a folder"), "{e}");
        let e = create(&file.join("sub")).unwrap_err().to_string();
        assert!(e.starts_with("cannot create this folder"), "{e}");
        let _ = std::fs::remove_dir_all(&base);
    }
}
