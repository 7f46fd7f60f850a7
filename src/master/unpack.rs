//! Unpacking an FMU for loading, with a cache of unpacked binaries.
//!
//! FMI 2.0 loads an FMU from a directory: its shared library from
//! `binaries/<platform>/` and its data from `resources/`. Inflating and
//! writing the library is most of what loading an FMU costs (about 4 ms of
//! the 5 ms per FMU here), and a batch of runs repeats it for the same
//! bytes every time. So the whole archive is unpacked once into a cache
//! directory named by the archive's content, and each load gets a fresh
//! temporary directory holding:
//!
//! - `modelDescription.xml` and `resources/` copied (an FMU may treat its
//!   resources as its own; a copy keeps the cache out of its reach), and
//! - `binaries` as a symbolic link to the cached copy.
//!
//! Content key: the archive's size and, for every entry, its name, CRC-32
//! and sizes, from the zip's central directory (no inflating to compute
//! it). Two archives with the same key have the same files.
//!
//! A cached entry is complete or absent: it is unpacked into a private
//! directory beside it and renamed into place, so concurrent processes
//! unpacking the same FMU each see either no entry or a whole one (the
//! first rename wins; the others drop theirs).
//!
//! One loaded library per instance, as without the cache: while a cached
//! binary is loaded in this process, a second load of the same FMU is
//! unpacked in full into its own directory (the dynamic loader would hand
//! out the already-loaded library for the same file), and a binary that
//! stays loaded for the life of the process (a pythonfmu binary) keeps its
//! cached copy to itself from then on.
//!
//! Where: `$UAAV_FMU_CACHE` when set (`off` or empty: no cache), else
//! `$XDG_CACHE_HOME/uaav/fmu`, else `$HOME/.cache/uaav/fmu`. An explicitly
//! named cache that cannot be used is an error; when the default location
//! cannot be used, loading unpacks in full, as without a cache.

use std::collections::HashSet;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Why an FMU archive cannot be unpacked.
#[derive(Debug, thiserror::Error)]
pub enum UnpackError {
    /// The archive is not a readable zip file.
    #[error("not a readable zip archive: {0}")]
    Archive(#[from] zip::result::ZipError),
    /// A file or directory could not be written or linked.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
}

/// Cache entries whose binary is loaded in this process now, or for good.
static IN_USE: Mutex<Option<HashSet<PathBuf>>> = Mutex::new(None);

/// An unpacked FMU: the directory it loads from (removed when dropped)
/// and its claim on the cached binary.
#[derive(Debug)]
pub struct Unpacked {
    /// The directory the FMU loads from.
    pub dir: tempfile::TempDir,
    /// Hold it as long as the library is loaded.
    pub claim: Claim,
}

/// A load's claim on a cached binary (module doc): released when dropped,
/// unless kept. Drop it after the library is unloaded.
#[derive(Debug, Default)]
pub struct Claim(Option<PathBuf>);

impl Claim {
    /// Keeps the cached binary to this process for good (its library is
    /// never unloaded, so later loads of the same FMU unpack their own).
    pub fn keep_loaded(&mut self) {
        self.0 = None;
    }
}

impl Drop for Claim {
    fn drop(&mut self) {
        if let Some(entry) = self.0.take() {
            if let Ok(mut set) = IN_USE.lock() {
                if let Some(set) = set.as_mut() {
                    set.remove(&entry);
                }
            }
        }
    }
}

/// Where unpacked binaries are cached.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Cache {
    /// No cache: every load unpacks the whole archive.
    Off,
    /// Cache in `dir`; `explicit`: the user named it, so it must be usable
    /// (otherwise loading falls back to unpacking in full).
    Dir {
        /// The cache directory (created when missing).
        dir: PathBuf,
        /// Named by the user (`UAAV_FMU_CACHE`).
        explicit: bool,
    },
}

impl Cache {
    /// The cache the environment asks for (module doc).
    pub fn from_env() -> Self {
        match std::env::var_os("UAAV_FMU_CACHE") {
            Some(v) if v.is_empty() || v == "off" => Cache::Off,
            Some(v) => Cache::Dir {
                dir: PathBuf::from(v),
                explicit: true,
            },
            None => std::env::var_os("XDG_CACHE_HOME")
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
                .or_else(|| {
                    std::env::var_os("HOME")
                        .filter(|v| !v.is_empty())
                        .map(|h| PathBuf::from(h).join(".cache"))
                })
                .map_or(Cache::Off, |base| Cache::Dir {
                    dir: base.join("uaav").join("fmu"),
                    explicit: false,
                }),
        }
    }
}

/// FNV-1a, 64 bits, over `bytes`, continuing from `h`.
fn fnv1a(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The content key of an archive (module doc).
fn content_key(bytes: &[u8], archive: &mut zip::ZipArchive<Cursor<&[u8]>>) -> u64 {
    let mut h = fnv1a(0xcbf2_9ce4_8422_2325, &(bytes.len() as u64).to_le_bytes());
    for i in 0..archive.len() {
        if let Ok(f) = archive.by_index_raw(i) {
            h = fnv1a(h, f.name_raw());
            h = fnv1a(h, &[0]);
            h = fnv1a(h, &f.crc32().to_le_bytes());
            h = fnv1a(h, &f.size().to_le_bytes());
            h = fnv1a(h, &f.compressed_size().to_le_bytes());
        }
    }
    h
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> UnpackError + '_ {
    move |source| UnpackError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Unpacks the FMU archive `bytes` into a fresh temporary directory, its
/// binaries from `cache` (module doc).
pub fn unpack(bytes: &[u8], cache: &Cache) -> Result<Unpacked, UnpackError> {
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes))?;
    let dir = tempfile::Builder::new()
        .prefix("uaav-fmu")
        .tempdir()
        .map_err(io(&std::env::temp_dir()))?;
    let Cache::Dir {
        dir: root,
        explicit,
    } = cache
    else {
        archive.extract(dir.path())?;
        return Ok(Unpacked {
            dir,
            claim: Claim::default(),
        });
    };
    let entry = root.join(format!("{:016x}", content_key(bytes, &mut archive)));
    let claimed = {
        let mut set = IN_USE.lock().unwrap_or_else(|e| e.into_inner());
        set.get_or_insert_with(HashSet::new).insert(entry.clone())
    };
    if !claimed {
        archive.extract(dir.path())?;
        return Ok(Unpacked {
            dir,
            claim: Claim::default(),
        });
    }
    let unpacked = Unpacked {
        dir,
        claim: Claim(Some(entry.clone())),
    };
    match cached(&mut archive, root, &entry) {
        Ok(()) => {}
        Err(e) if *explicit => return Err(e),
        Err(_) => {
            // The default location is unusable: unpack in full instead.
            archive.extract(unpacked.dir.path())?;
            return Ok(unpacked);
        }
    }
    // The model description and the resources as files, the binaries linked.
    for i in 0..archive.len() {
        let mut f = archive.by_index(i)?;
        let Some(rel) = f.enclosed_name() else {
            continue;
        };
        let is_md = rel == Path::new("modelDescription.xml");
        if !(is_md || rel.starts_with("resources")) {
            continue;
        }
        let out = unpacked.dir.path().join(&rel);
        if f.is_dir() {
            std::fs::create_dir_all(&out).map_err(io(&out))?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(io(parent))?;
        }
        let mut file = std::fs::File::create(&out).map_err(io(&out))?;
        std::io::copy(&mut f, &mut file).map_err(io(&out))?;
    }
    let binaries = entry.join("binaries");
    if binaries.is_dir() {
        let link = unpacked.dir.path().join("binaries");
        std::os::unix::fs::symlink(&binaries, &link).map_err(io(&link))?;
    }
    Ok(unpacked)
}

/// Makes sure `entry` (in `root`) holds the whole unpacked archive.
fn cached(
    archive: &mut zip::ZipArchive<Cursor<&[u8]>>,
    root: &Path,
    entry: &Path,
) -> Result<(), UnpackError> {
    if entry.is_dir() {
        return Ok(());
    }
    std::fs::create_dir_all(root).map_err(io(root))?;
    let partial = tempfile::Builder::new()
        .prefix(".partial-")
        .tempdir_in(root)
        .map_err(io(root))?;
    archive.extract(partial.path())?;
    let staged = partial.keep();
    match std::fs::rename(&staged, entry) {
        Ok(()) => Ok(()),
        // Another process put the same entry in place first.
        Err(_) if entry.is_dir() => {
            let _ = std::fs::remove_dir_all(&staged);
            Ok(())
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staged);
            Err(UnpackError::Io {
                path: entry.to_path_buf(),
                source: e,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    /// Whether the FMU in `dir` loads its binaries from the cache.
    fn is_cached(dir: &Path) -> bool {
        dir.join("binaries").is_symlink()
    }

    /// An FMU-shaped archive: a model description, a binary, a resource and
    /// a documentation page (the binary is not loaded here).
    fn archive(binary: &[u8]) -> Vec<u8> {
        let mut w = zip::ZipWriter::new(Cursor::new(Vec::new()));
        let opt = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        for (name, data) in [
            ("modelDescription.xml", b"<fmiModelDescription/>".as_slice()),
            ("binaries/linux64/M.so", binary),
            ("resources/table.txt", b"1 2 3".as_slice()),
            ("documentation/index.html", b"<p>M</p>".as_slice()),
        ] {
            w.start_file(name, opt).unwrap();
            w.write_all(data).unwrap();
        }
        w.finish().unwrap().into_inner()
    }

    fn cache_in(dir: &Path) -> Cache {
        Cache::Dir {
            dir: dir.join("cache"),
            explicit: true,
        }
    }

    fn entries(root: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(root)
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }

    #[test]
    fn a_second_load_uses_the_cached_binary_and_copies_the_rest() {
        let tmp = tempfile::tempdir().unwrap();
        let cache = cache_in(tmp.path());
        let bytes = archive(b"binary one");
        let first = unpack(&bytes, &cache).unwrap();
        assert!(is_cached(first.dir.path()));
        let cached_so =
            std::fs::canonicalize(first.dir.path().join("binaries/linux64/M.so")).unwrap();
        let stamp = std::fs::metadata(&cached_so).unwrap().modified().unwrap();
        drop(first);
        let second = unpack(&bytes, &cache).unwrap();
        let d = second.dir.path();
        assert!(is_cached(d));
        assert_eq!(
            std::fs::read(d.join("binaries/linux64/M.so")).unwrap(),
            b"binary one"
        );
        assert_eq!(
            std::fs::canonicalize(d.join("binaries/linux64/M.so")).unwrap(),
            cached_so
        );
        assert_eq!(
            std::fs::metadata(&cached_so).unwrap().modified().unwrap(),
            stamp
        );
        // The description and the resources are the load's own files.
        assert!(!d.join("resources").is_symlink());
        assert_eq!(
            std::fs::read(d.join("resources/table.txt")).unwrap(),
            b"1 2 3"
        );
        assert_eq!(
            std::fs::read(d.join("modelDescription.xml")).unwrap(),
            b"<fmiModelDescription/>"
        );
        // One entry, nothing half-written left beside it.
        assert_eq!(entries(&tmp.path().join("cache")).len(), 1);
        // Dropping the load removes its directory, not the cache.
        let gone = d.to_path_buf();
        drop(second);
        assert!(!gone.exists());
        assert!(cached_so.is_file());
    }

    #[test]
    fn other_contents_get_other_entries() {
        let tmp = tempfile::tempdir().unwrap();
        let cache = cache_in(tmp.path());
        let a = unpack(&archive(b"binary one"), &cache).unwrap();
        let b = unpack(&archive(b"binary two"), &cache).unwrap();
        assert_eq!(
            std::fs::read(b.dir.path().join("binaries/linux64/M.so")).unwrap(),
            b"binary two"
        );
        assert_eq!(
            std::fs::read(a.dir.path().join("binaries/linux64/M.so")).unwrap(),
            b"binary one"
        );
        assert_eq!(entries(&tmp.path().join("cache")).len(), 2);
    }

    #[test]
    fn a_second_live_load_of_the_same_fmu_gets_its_own_binary() {
        let tmp = tempfile::tempdir().unwrap();
        let cache = cache_in(tmp.path());
        let bytes = archive(b"binary three");
        let first = unpack(&bytes, &cache).unwrap();
        let second = unpack(&bytes, &cache).unwrap();
        assert!(is_cached(first.dir.path()));
        assert!(!is_cached(second.dir.path()));
        assert_eq!(
            std::fs::read(second.dir.path().join("binaries/linux64/M.so")).unwrap(),
            b"binary three"
        );
        drop(second);
        drop(first);
        // Released: the next load is from the cache again.
        assert!(is_cached(unpack(&bytes, &cache).unwrap().dir.path()));
    }

    #[test]
    fn a_binary_kept_loaded_keeps_its_cached_copy() {
        let tmp = tempfile::tempdir().unwrap();
        let cache = cache_in(tmp.path());
        let bytes = archive(b"binary four");
        let mut first = unpack(&bytes, &cache).unwrap();
        first.claim.keep_loaded();
        drop(first);
        assert!(!is_cached(unpack(&bytes, &cache).unwrap().dir.path()));
    }

    #[test]
    fn without_a_cache_everything_is_unpacked() {
        let u = unpack(&archive(b"binary five"), &Cache::Off).unwrap();
        let d = u.dir.path();
        assert!(!is_cached(d));
        assert_eq!(
            std::fs::read(d.join("binaries/linux64/M.so")).unwrap(),
            b"binary five"
        );
        assert!(d.join("documentation/index.html").is_file());
    }

    #[test]
    fn an_unusable_named_cache_is_an_error_and_the_default_one_falls_back() {
        let tmp = tempfile::tempdir().unwrap();
        let file = tmp.path().join("not-a-directory");
        std::fs::write(&file, "x").unwrap();
        let bytes = archive(b"binary six");
        let named = Cache::Dir {
            dir: file.join("fmu"),
            explicit: true,
        };
        let e = unpack(&bytes, &named).unwrap_err().to_string();
        assert!(e.contains("not-a-directory"), "{e}");
        let default = Cache::Dir {
            dir: file.join("fmu"),
            explicit: false,
        };
        let u = unpack(&bytes, &default).unwrap();
        assert!(!is_cached(u.dir.path()));
        assert_eq!(
            std::fs::read(u.dir.path().join("binaries/linux64/M.so")).unwrap(),
            b"binary six"
        );
    }

    #[test]
    fn not_a_zip_is_refused() {
        let e = unpack(b"not a zip", &Cache::Off).unwrap_err();
        assert!(matches!(e, UnpackError::Archive(_)), "{e}");
    }
}
