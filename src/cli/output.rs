//! Writing output files: atomically (a temporary file in the same folder, then a rename), and
//! never over one of the command's inputs.

use miette::Diagnostic;
use std::io::Write;
use std::path::Path;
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

    /// The file could not be written.
    #[error("{path}: {message}")]
    #[diagnostic(code(aerie::output::io))]
    Io { path: String, message: String },
}

/// Writes `bytes` to `path` through a temporary file and a rename, so that a reader never
/// sees half a file and a failure leaves any earlier file as it was; refuses a path that is
/// one of `inputs` (compared after resolving links and `..`).
pub fn write_atomic(path: &Path, bytes: &[u8], inputs: &[&Path]) -> Result<(), OutputError> {
    let shown = path.display().to_string();
    let io = |e: std::io::Error| OutputError::Io {
        path: shown.clone(),
        message: e.to_string(),
    };
    if let Ok(target) = path.canonicalize()
        && inputs
            .iter()
            .any(|i| i.canonicalize().is_ok_and(|i| i == target))
    {
        return Err(OutputError::OverwritesInput { path: shown });
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| OutputError::Io {
        path: shown.clone(),
        message: "not a file name".into(),
    })?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    // A file rewritten in place (`aerie fmt --write`) keeps its permissions.
    let keep = std::fs::metadata(path).ok().map(|m| m.permissions());
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .and_then(|()| keep.map_or(Ok(()), |p| std::fs::set_permissions(&tmp, p)))
        .and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}
