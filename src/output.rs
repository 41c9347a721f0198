//! Writing output files safely: every command that writes files declares its inputs and claims
//! its output paths first ([`Outputs::claim`]), so that an output naming an input (the same
//! file, also through a symbolic or a hard link, or `..`) or two outputs naming one file are
//! refused before anything is computed; the files are written only when all of them are ready
//! ([`Outputs::commit`]), each through a temporary file in its folder and a rename, so that a
//! reader never sees half a file and a failure leaves every earlier file as it was. An output
//! that names a device or a FIFO (`/dev/null`, `/dev/stdout`) is written in place instead: a
//! rename over it would replace the device with a file. So is an existing file with several
//! hard links (`aerie fmt --write` on a file linked into two folders): a rename would give the
//! path a new file and leave the other names with the old text, so its new text goes into the
//! same file (after its temporary copy is complete, which is kept, and named in the error, if
//! the rewrite fails).

mod words;
pub use words::{count, either, rounded};

use crate::input::OsError;
use miette::Diagnostic;
use std::io::Write;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error, Diagnostic)]
pub enum OutputError {
    /// The output path names one of the inputs.
    #[error("{path}: the output would overwrite an input of this command")]
    #[diagnostic(
        code(aerie::output::overwrites_input),
        help("write the output to another file")
    )]
    OverwritesInput { path: String },

    /// Two outputs of one command name the same file.
    #[error("{path}: named as two outputs of this command (also {other})")]
    #[diagnostic(
        code(aerie::output::same_output),
        help("give each output its own file")
    )]
    SameOutput { path: String, other: String },

    /// A plan holds a number that is not finite (an infinite cost, a NaN argument), which JSON
    /// cannot carry.
    #[error("plan {plan} holds a number that is not finite at `{at}`, which JSON cannot carry")]
    #[diagnostic(
        code(aerie::output::not_finite),
        help("`--format text` or `jshop2` prints it")
    )]
    NotFinite {
        plan: usize,
        /// Where in the plan's JSON object, as `.cost` or `.steps[2].args[0]`.
        at: String,
    },

    /// The folder named for a command's files is a file (or lies under one).
    #[error("{path}: not a folder, so the files cannot be written into it")]
    #[diagnostic(
        code(aerie::output::not_a_folder),
        help("name a folder (it is created if missing), or move the file away")
    )]
    NotAFolder { path: String },

    /// The path names no file (`..`, `/`).
    #[error("cannot write {path}: not a file name")]
    #[diagnostic(code(aerie::output::io))]
    NotAFileName { path: String },

    /// The path names a folder.
    #[error("cannot write {path}: it is a folder")]
    #[diagnostic(code(aerie::output::io))]
    IsAFolder { path: String },

    /// The path is a symbolic link that leads, through more than `max` links, to no file.
    #[error("cannot write {path}: a loop of symbolic links (more than {max} in a row)")]
    #[diagnostic(code(aerie::output::io))]
    LinkLoop { path: String, max: usize },

    /// The folder the file would be written in does not exist.
    #[error("cannot write {path}: the folder {folder} does not exist")]
    #[diagnostic(code(aerie::output::io))]
    NoFolder { path: String, folder: String },

    /// A file with other names (hard links) was rewritten in place and the writing failed: it
    /// may be cut short, and its new text is kept in the temporary file `kept`.
    #[error("cannot write {path}: {error} (the file may be cut short; its new text is in {kept})")]
    #[diagnostic(code(aerie::output::io))]
    CutShort {
        path: String,
        kept: String,
        #[source]
        error: OsError,
    },

    /// The operating system refused to write the file.
    #[error("cannot write {path}: {error}")]
    #[diagnostic(code(aerie::output::io))]
    Io {
        path: String,
        #[source]
        error: OsError,
    },
}

/// What makes two paths the same file: its device and inode when it exists, else its
/// resolved folder and name.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Identity {
    Inode(u64, u64),
    Path(PathBuf),
}

fn identity(path: &Path) -> Option<Identity> {
    if let Ok(m) = std::fs::metadata(path) {
        return Some(Identity::Inode(m.dev(), m.ino()));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let dir = dir.canonicalize().ok()?;
    Some(Identity::Path(dir.join(path.file_name()?)))
}

/// One claimed output: where it goes (through links) and what it will hold.
struct Claim {
    path: PathBuf,
    shown: String,
    target: PathBuf,
    id: Option<Identity>,
    bytes: Option<Vec<u8>>,
    /// The path names a device, a FIFO or a socket (`/dev/null`, `/dev/stdout`, a named
    /// pipe): written in place, since renaming a file over it would replace the device itself.
    in_place: bool,
    /// The path names a regular file with more than one hard link: its temporary copy is
    /// copied into it (the same inode) instead of renamed over it, so that every name of the
    /// file sees the new text.
    linked: bool,
}

/// The outputs of one command (see the module documentation).
pub struct Outputs {
    inputs: Vec<Identity>,
    claims: Vec<Claim>,
}

/// An output claimed with [`Outputs::claim`], to give its contents with [`Outputs::set`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot(usize);

impl Outputs {
    /// The outputs of a command that reads `inputs`.
    pub fn new<P: AsRef<Path>>(inputs: impl IntoIterator<Item = P>) -> Outputs {
        Outputs {
            inputs: inputs
                .into_iter()
                .filter_map(|p| std::fs::metadata(p.as_ref()).ok())
                .map(|m| Identity::Inode(m.dev(), m.ino()))
                .collect(),
            claims: Vec::new(),
        }
    }

    /// Claims `path` as an output: refused when it is an input or an output claimed before.
    /// A symbolic link is written through (the link stays, its target gets the new text, also a
    /// target that does not exist yet: `through_links`).
    pub fn claim(&mut self, path: &Path) -> Result<Slot, OutputError> {
        let shown = path.display().to_string();
        if path.file_name().is_none() {
            return Err(OutputError::NotAFileName { path: shown });
        }
        if std::fs::metadata(path).is_ok_and(|m| m.is_dir()) {
            return Err(OutputError::IsAFolder { path: shown });
        }
        let target = through_links(path, &shown)?;
        let meta = std::fs::metadata(&target).ok();
        let in_place = meta.as_ref().is_some_and(|m| !m.is_file());
        let linked = meta.as_ref().is_some_and(|m| m.is_file() && m.nlink() > 1);
        let id = identity(&target);
        if id.as_ref().is_some_and(|id| self.inputs.contains(id)) {
            return Err(OutputError::OverwritesInput { path: shown });
        }
        if let Some(c) = self.claims.iter().find(|c| id.is_some() && c.id == id) {
            return Err(OutputError::SameOutput {
                path: shown,
                other: c.shown.clone(),
            });
        }
        self.claims.push(Claim {
            path: path.to_path_buf(),
            shown,
            target,
            id,
            bytes: None,
            in_place,
            linked,
        });
        Ok(Slot(self.claims.len() - 1))
    }

    /// The contents of a claimed output.
    pub fn set(&mut self, slot: Slot, bytes: impl Into<Vec<u8>>) {
        self.claims[slot.0].bytes = Some(bytes.into());
    }

    /// Writes every output that has its contents: first each to a temporary file next to it,
    /// then, when all are written, renames them over their paths. Nothing is renamed if one
    /// temporary file cannot be written. An output that is a device or a FIFO is written in
    /// place, after the temporary files and before the renames; a file with several hard links
    /// gets its temporary file's text in place of a rename. Returns the paths written (as
    /// claimed, in the order claimed): what a command may say it wrote.
    pub fn commit(self) -> Result<Vec<PathBuf>, OutputError> {
        let mut written: Vec<(PathBuf, &Claim)> = Vec::new();
        let cleanup = |written: &[(PathBuf, &Claim)]| {
            for (tmp, _) in written {
                let _ = std::fs::remove_file(tmp);
            }
        };
        for c in self.claims.iter().filter(|c| !c.in_place) {
            let Some(bytes) = &c.bytes else { continue };
            match temporary(&c.target, bytes) {
                Ok(tmp) => written.push((tmp, c)),
                Err(e) => {
                    cleanup(&written);
                    return Err(not_written(&c.shown, &c.target, e));
                }
            }
        }
        for c in self.claims.iter().filter(|c| c.in_place) {
            let Some(bytes) = &c.bytes else { continue };
            let done = std::fs::OpenOptions::new()
                .write(true)
                .open(&c.path)
                .and_then(|mut f| f.write_all(bytes));
            if let Err(e) = done {
                cleanup(&written);
                return Err(OutputError::Io {
                    path: c.shown.clone(),
                    error: e.into(),
                });
            }
        }
        for (i, (tmp, c)) in written.iter().enumerate() {
            let done = if c.linked {
                rewrite(&c.target, c.bytes.as_deref().unwrap_or_default()).map_err(|e| {
                    // The temporary file holds the whole new text: kept for the user.
                    OutputError::CutShort {
                        path: c.shown.clone(),
                        kept: tmp.display().to_string(),
                        error: e.into(),
                    }
                })
            } else {
                std::fs::rename(tmp, &c.target).map_err(|e| OutputError::Io {
                    path: c.shown.clone(),
                    error: e.into(),
                })
            };
            if let Err(e) = done {
                cleanup(&written[i + usize::from(c.linked)..]);
                return Err(e);
            }
            if c.linked {
                let _ = std::fs::remove_file(tmp);
            }
        }
        Ok(self
            .claims
            .iter()
            .filter(|c| c.bytes.is_some())
            .map(|c| c.path.clone())
            .collect())
    }
}

/// The most symbolic links followed from an output's path (as Linux's `MAXSYMLINKS`).
const MAX_LINKS: usize = 40;

/// The file that writing `path` lands on: `path` itself, or, when it is a symbolic link, the
/// file the link names (through further links), also when that file does not exist yet, so
/// that a dangling link is written through too (its target created), never replaced by a
/// file, and is the same output as its target. An error for a loop of links.
fn through_links(path: &Path, shown: &str) -> Result<PathBuf, OutputError> {
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        if !std::fs::symlink_metadata(&at).is_ok_and(|m| m.is_symlink()) {
            return Ok(at.canonicalize().unwrap_or(at));
        }
        let to = std::fs::read_link(&at).map_err(|e| OutputError::Io {
            path: shown.into(),
            error: e.into(),
        })?;
        at = match at.parent() {
            Some(dir) if to.is_relative() => dir.join(to),
            _ => to,
        };
    }
    Err(OutputError::LinkLoop {
        path: shown.into(),
        max: MAX_LINKS,
    })
}

/// Writes `bytes` into the file `target` itself (truncated first), to disk.
fn rewrite(target: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .truncate(true)
        .open(target)?;
    file.write_all(bytes)?;
    file.sync_all()
}

/// Why `target` (shown as `path`) could not be written: a missing folder said as such.
fn not_written(path: &str, target: &Path, e: std::io::Error) -> OutputError {
    let dir = target.parent().filter(|d| !d.as_os_str().is_empty());
    match dir {
        Some(d) if e.kind() == std::io::ErrorKind::NotFound && !d.is_dir() => {
            OutputError::NoFolder {
                path: path.into(),
                folder: d.display().to_string(),
            }
        }
        _ => OutputError::Io {
            path: path.into(),
            error: e.into(),
        },
    }
}

/// Writes `bytes` to a new temporary file in the folder of `target` (keeping the permissions of
/// a file it will replace, e.g. for `aerie fmt --write`) and returns its path.
fn temporary(target: &Path, bytes: &[u8]) -> std::io::Result<PathBuf> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    let keep = std::fs::metadata(target).ok().map(|m| m.permissions());
    let mut n = 0;
    loop {
        let tmp = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
        let mut file = match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 100 => {
                n += 1;
                continue;
            }
            Err(e) => return Err(e),
        };
        let done = file
            .write_all(bytes)
            .and_then(|()| file.sync_all())
            .and_then(|()| keep.map_or(Ok(()), |p| std::fs::set_permissions(&tmp, p)));
        return match done {
            Ok(()) => Ok(tmp),
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                Err(e)
            }
        };
    }
}

/// Writes one output of a command that reads `inputs` (see [`Outputs`]).
pub fn write_atomic(path: &Path, bytes: &[u8], inputs: &[&Path]) -> Result<(), OutputError> {
    let mut out = Outputs::new(inputs.iter().copied());
    let slot = out.claim(path)?;
    out.set(slot, bytes);
    out.commit().map(drop)
}
