//! Output files, written whole or not at all: every file goes to a temporary name in its
//! directory and is renamed into place once complete.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::Failure;

/// Files to write into one directory, committed together at the end.
#[derive(Default)]
pub struct OutputSet {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl OutputSet {
    /// Adds a file (relative to the output directory) with its bytes.
    pub fn add(&mut self, rel: impl Into<PathBuf>, bytes: Vec<u8>) {
        self.files.push((rel.into(), bytes));
    }

    /// Writes every file: first all to temporary names, then renames them all.
    pub fn commit(self, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
        let err = |p: &Path, e: std::io::Error| {
            Failure::Runtime(format!("cannot write {}: {e}", p.display()))
        };
        let mut staged = Vec::new();
        for (rel, bytes) in &self.files {
            let path = dir.join(rel);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).map_err(|e| err(parent, e))?;
            }
            let tmp = path.with_file_name(format!(
                ".{}.tmp",
                path.file_name()
                    .map(|n| n.to_string_lossy())
                    .unwrap_or_default()
            ));
            let write = || -> std::io::Result<()> {
                let mut f = std::fs::File::create(&tmp)?;
                f.write_all(bytes)?;
                f.sync_all()
            };
            if let Err(e) = write() {
                let _ = std::fs::remove_file(&tmp);
                for (t, _) in &staged {
                    let _ = std::fs::remove_file(t);
                }
                return Err(err(&path, e));
            }
            staged.push((tmp, path));
        }
        let mut done = Vec::new();
        for (tmp, path) in staged {
            std::fs::rename(&tmp, &path).map_err(|e| err(&path, e))?;
            done.push(path);
        }
        Ok(done)
    }
}
