//! Atomic outputs: a file (or a ROS 2 bag directory) is written under a temporary name in the
//! target's folder ([`tempfile`]) and renamed onto the target only when it is complete. A
//! rename within one file system replaces the target in one step (POSIX `rename(2)`), so a run
//! that fails leaves an existing output as it was and no partial file behind; the temporary
//! is removed when dropped.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use anyhow::Context;

/// The folder that holds `path` ("." for a bare file name).
fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

fn builder() -> tempfile::Builder<'static, 'static> {
    let mut b = tempfile::Builder::new();
    b.prefix(".sextant-").suffix(".part");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // What `File::create` gives (0o666 less the umask), not tempfile's private 0o600.
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    b
}

/// Writes the file `path` with `write`, which gets a buffered writer on the temporary file
/// and must flush it; `path` is replaced only if `write` succeeds.
pub(crate) fn write_file<T>(
    path: &Path,
    write: impl FnOnce(BufWriter<File>) -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    let tmp = builder()
        .tempfile_in(folder(path))
        .with_context(|| format!("creating a temporary file beside {}", path.display()))?;
    let file = tmp
        .as_file()
        .try_clone()
        .with_context(|| format!("creating {}", path.display()))?;
    let out = write(BufWriter::new(file))?;
    tmp.persist(path)
        .map_err(|e| anyhow::anyhow!("replacing {}: {}", path.display(), e.error))?;
    Ok(out)
}

/// Writes the directory `path` with `write`, which gets the path of a new directory of the
/// same name inside a temporary folder; an existing `path` is replaced only if `write`
/// succeeds.
pub(crate) fn write_dir<T>(
    path: &Path,
    write: impl FnOnce(&Path) -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    let name = path
        .file_name()
        .with_context(|| format!("{}: an output directory needs a name", path.display()))?;
    let tmp = builder()
        .tempdir_in(folder(path))
        .with_context(|| format!("creating a temporary folder beside {}", path.display()))?;
    let fresh = tmp.path().join(name);
    let out = write(&fresh)?;
    if path.exists() {
        // Moved into the temporary folder, which removes it when dropped.
        std::fs::rename(path, tmp.path().join(".old"))
            .with_context(|| format!("replacing {}", path.display()))?;
    }
    std::fs::rename(&fresh, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_keeps_the_old_file_and_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.txt");
        std::fs::write(&p, "old").unwrap();
        let r: anyhow::Result<()> = write_file(&p, |mut w| {
            std::io::Write::write_all(&mut w, b"partial")?;
            std::io::Write::flush(&mut w)?;
            anyhow::bail!("point 7 is bad")
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        write_file(&p, |mut w| Ok(std::io::Write::write_all(&mut w, b"new")?)).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
    }

    #[test]
    fn directories_are_replaced_whole() {
        let dir = tempfile::tempdir().unwrap();
        let bag = dir.path().join("bag");
        std::fs::create_dir(&bag).unwrap();
        std::fs::write(bag.join("old"), "x").unwrap();
        let r: anyhow::Result<()> = write_dir(&bag, |d| {
            std::fs::create_dir(d)?;
            anyhow::bail!("failed")
        });
        assert!(r.is_err() && bag.join("old").exists());
        write_dir(&bag, |d| Ok(std::fs::create_dir_all(d.join("x"))?)).unwrap();
        assert!(bag.join("x").exists() && !bag.join("old").exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
