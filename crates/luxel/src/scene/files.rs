//! Where the files a scene names come from: models, material libraries,
//! textures, environment maps and glTF buffers are all read through a
//! [`FileSource`], so a scene can be loaded from the disk ([`Disk`]), from
//! memory ([`InMemory`], e.g. on a machine that received the files over the
//! network), and its files gathered as they are read ([`Recording`]).

use std::collections::HashMap;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Reads the files a scene names, by the path the scene gives them
/// (joined to the folder of the file that names them).
pub trait FileSource: Sync {
    /// The whole file at `path`.
    ///
    /// # Errors
    /// The I/O error (`NotFound` for a file that is not there).
    fn read(&self, path: &Path) -> io::Result<Vec<u8>>;

    /// Whether there is a file at `path`.
    fn is_file(&self, path: &Path) -> bool;
}

/// The file system.
#[derive(Clone, Copy, Debug, Default)]
pub struct Disk;

impl FileSource for Disk {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        std::fs::read(path)
    }

    fn is_file(&self, path: &Path) -> bool {
        path.is_file()
    }
}

/// Files held in memory, by path.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct InMemory {
    files: HashMap<PathBuf, Vec<u8>>,
}

impl InMemory {
    /// No files.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds (or replaces) the file at `path`.
    pub fn insert(&mut self, path: impl Into<PathBuf>, bytes: Vec<u8>) {
        self.files.insert(path.into(), bytes);
    }

    /// Adds (or replaces) every file of `other`.
    pub fn extend(&mut self, other: InMemory) {
        self.files.extend(other.files);
    }

    /// Every file, by path.
    #[must_use]
    pub fn files(&self) -> &HashMap<PathBuf, Vec<u8>> {
        &self.files
    }
}

impl FileSource for InMemory {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        self.files.get(path).cloned().ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file among the scene's files"))
    }

    fn is_file(&self, path: &Path) -> bool {
        self.files.contains_key(path)
    }
}

/// Reads through another source and keeps a copy of every file read, so
/// that what a scene needs can be sent elsewhere.
pub struct Recording<'a> {
    inner: &'a dyn FileSource,
    read: Mutex<InMemory>,
}

impl<'a> Recording<'a> {
    /// Records what is read from `inner`.
    #[must_use]
    pub fn new(inner: &'a dyn FileSource) -> Self {
        Self { inner, read: Mutex::new(InMemory::new()) }
    }

    /// The files read so far.
    #[must_use]
    pub fn into_files(self) -> InMemory {
        self.read.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl FileSource for Recording<'_> {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        let bytes = self.inner.read(path)?;
        self.read.lock().unwrap_or_else(std::sync::PoisonError::into_inner).insert(path, bytes.clone());
        Ok(bytes)
    }

    fn is_file(&self, path: &Path) -> bool {
        self.inner.is_file(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_reads_what_was_put_and_recording_keeps_what_was_read() {
        let mut mem = InMemory::new();
        mem.insert("a/b.obj", b"v 0 0 0".to_vec());
        assert_eq!(mem.read(Path::new("a/b.obj")).unwrap(), b"v 0 0 0");
        assert_eq!(mem.read(Path::new("a/c.obj")).unwrap_err().kind(), io::ErrorKind::NotFound);
        assert!(mem.is_file(Path::new("a/b.obj")) && !mem.is_file(Path::new("a")));
        let rec = Recording::new(&mem);
        rec.read(Path::new("a/b.obj")).unwrap();
        assert!(rec.read(Path::new("missing")).is_err());
        assert_eq!(rec.into_files(), mem);
    }
}
