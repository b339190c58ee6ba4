//! Atomic output: every file is written to a temporary sibling and renamed into place, so an
//! interrupted or failed run never leaves a truncated file where a complete one was.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {source}")]
pub struct OutputError {
    pub path: PathBuf,
    #[source]
    pub source: std::io::Error,
}

/// The temporary sibling used for `path` (same directory, so the rename is atomic).
/// Keeps the extension last (`x.tmp.png`) so format-by-extension writers still work.
fn temp_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!(
            ".{stem}.{}.tmp.{}",
            std::process::id(),
            ext.to_string_lossy()
        ),
        None => format!(".{stem}.{}.tmp", std::process::id()),
    };
    path.with_file_name(name)
}

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let err = |source| OutputError {
        path: path.to_path_buf(),
        source,
    };
    let tmp = temp_path(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(err)
}

/// Why [`check_replaceable`] refuses a directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    /// The path cannot be used at all (the reason, in words).
    Unusable(String),
    /// A non-empty directory that `marked` does not recognize as a command's earlier output.
    Foreign,
}

/// Whether [`replace_dir`] may put a new directory at `out`: it is missing, an empty directory,
/// or a directory `marked` recognizes as an earlier output of the same command (never a symbolic
/// link, a file, or a path without a directory name).
pub fn check_replaceable(out: &Path, marked: impl FnOnce(&Path) -> bool) -> Result<(), Refusal> {
    let bad = |why: &str| Err(Refusal::Unusable(why.to_string()));
    if out.file_name().is_none() {
        return bad("names no directory (the path must end in a directory name)");
    }
    let meta = match std::fs::symlink_metadata(out) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return bad(&format!("cannot inspect it: {e}")),
        Ok(m) => m,
    };
    if meta.file_type().is_symlink() {
        return bad("is a symbolic link: give the directory itself");
    }
    if !meta.is_dir() {
        return bad("exists and is not a directory");
    }
    let empty = match std::fs::read_dir(out) {
        Ok(mut entries) => entries.next().is_none(),
        Err(e) => return bad(&format!("cannot list the directory: {e}")),
    };
    if empty || marked(out) {
        Ok(())
    } else {
        Err(Refusal::Foreign)
    }
}

/// Fills a fresh temporary sibling directory of `out` with `fill`, then puts it in the place
/// of `out` (a directory already there is removed only once the new one is in place; on any
/// error the temporary directory is removed and `out` is left as it was). `tag` names the
/// temporary (`.{out name}.{tag}.{pid}.tmp`). The caller decides whether `out` may be replaced.
pub fn replace_dir<T, E: From<OutputError>>(
    out: &Path,
    tag: &str,
    fill: impl FnOnce(&Path) -> Result<T, E>,
) -> Result<T, E> {
    let fail = |path: &Path, source: std::io::Error| {
        E::from(OutputError {
            path: path.to_path_buf(),
            source,
        })
    };
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    std::fs::create_dir_all(&parent).map_err(|e| fail(&parent, e))?;
    let tag = format!(".{name}.{tag}.{}", std::process::id());
    let tmp = parent.join(format!("{tag}.tmp"));
    let old = parent.join(format!("{tag}.old"));
    let _ = std::fs::remove_dir_all(&tmp);
    let result = (|| {
        std::fs::create_dir(&tmp).map_err(|e| fail(&tmp, e))?;
        let value = fill(&tmp)?;
        if out.exists() {
            std::fs::rename(out, &old).map_err(|e| fail(out, e))?;
            if let Err(e) = std::fs::rename(&tmp, out) {
                let _ = std::fs::rename(&old, out);
                return Err(fail(out, e));
            }
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&tmp, out).map_err(|e| fail(out, e))?;
        }
        Ok(value)
    })();
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("tvsmc-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.csv");
        write_atomic(&p, b"x\n1\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"x\n1\n");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .contains(".tmp")
            })
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
