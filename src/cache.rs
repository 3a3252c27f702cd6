//! `check`'s verdict cache: a folder of entries, each named by the key of one scenario's run
//! and holding what `check` reports of it (the bytes are [`crate::suite`]'s to give).
//!
//! - **The key** of a scenario hashes everything its verdict depends on: the cache's format,
//!   cosim's build (its version, its enabled features and a hash of the running executable's
//!   bytes and of the shared libraries it runs with, so that a rebuilt binary or another C
//!   library never serves an older one's verdicts), the check's options
//!   that change verdicts, the scenario file's path as given (check's reports name it), the
//!   bytes of every file the scenario reads ([`Scenario::input_files`]: the scenario, the robot
//!   file, its meshes, the plan (CSV or bag), the load-cell data, the controller file), and the
//!   scenario as loaded (its whole `Debug` form: the xacro expansion with every file xacro
//!   included and its arguments, the package folders the meshes resolved in, the robot and the
//!   plan as both sides see them). An input that cannot be read gives no key: that scenario
//!   runs and nothing of it is stored.
//! - **An entry** is `<key>.json`: its first line the hash of the rest, then the payload. One
//!   whose hash, key or payload does not match is a miss (it is rerun and replaced), never an
//!   error. Entries are written through [`OutDir::add`]: into a temporary folder, then renamed
//!   into place, so a reader never sees half of one and a signal leaves no temporary.
//! - The hash is [`Hash128`]: two 64-bit multiply–rotate lanes over 8-byte words, finished by
//!   murmur3's mixer; each step is a bijection of the state for a given word, so any one changed
//!   word always changes the hash. Written here: no hash crate is built by the lean build.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::output::{Mode, OutDir};
use crate::scenario::Scenario;

/// The version of the entries' layout and of the key's recipe: a change to either changes it.
const FORMAT: &str = "cosim verdict cache 1";

/// A streaming 128-bit hash (not cryptographic: it detects changes, it does not resist forgery).
#[derive(Debug, Clone)]
pub(crate) struct Hash128 {
    lanes: [u64; 2],
    /// Bytes not yet hashed (less than a block).
    pending: [u8; 16],
    pending_len: usize,
    total_bytes: u64,
}

const M0: u64 = 0x9E37_79B9_7F4A_7C15;
const M1: u64 = 0xC2B2_AE3D_27D4_EB4F;

/// murmur3's 64-bit finaliser: every input bit reaches every output bit.
fn fmix64(mut k: u64) -> u64 {
    k ^= k >> 33;
    k = k.wrapping_mul(0xFF51_AFD7_ED55_8CCD);
    k ^= k >> 33;
    k = k.wrapping_mul(0xC4CE_B9FE_1A85_EC53);
    k ^ (k >> 33)
}

impl Default for Hash128 {
    fn default() -> Self {
        Hash128 {
            lanes: [0x6A09_E667_F3BC_C908, 0xBB67_AE85_84CA_A73B],
            pending: [0; 16],
            pending_len: 0,
            total_bytes: 0,
        }
    }
}

impl Hash128 {
    fn block(&mut self, b: &[u8]) {
        let w0 = u64::from_le_bytes(b[..8].try_into().expect("8 bytes"));
        let w1 = u64::from_le_bytes(b[8..16].try_into().expect("8 bytes"));
        let [a, c] = &mut self.lanes;
        *a = (*a ^ w0).wrapping_mul(M0).rotate_left(29);
        *c = (*c ^ w1 ^ w0.rotate_left(17))
            .wrapping_mul(M1)
            .rotate_left(31);
    }

    /// Hashes `bytes` after what was hashed before.
    pub(crate) fn update(&mut self, mut bytes: &[u8]) {
        self.total_bytes += bytes.len() as u64;
        if self.pending_len > 0 {
            let take = (16 - self.pending_len).min(bytes.len());
            self.pending[self.pending_len..self.pending_len + take].copy_from_slice(&bytes[..take]);
            self.pending_len += take;
            bytes = &bytes[take..];
            if self.pending_len < 16 {
                return;
            }
            let block = self.pending;
            self.block(&block);
            self.pending_len = 0;
        }
        let mut blocks = bytes.chunks_exact(16);
        for b in &mut blocks {
            self.block(b);
        }
        let rest = blocks.remainder();
        self.pending[..rest.len()].copy_from_slice(rest);
        self.pending_len = rest.len();
    }

    /// Hashes a string and its length (so that consecutive fields cannot run into each other).
    pub(crate) fn field(&mut self, s: &str) {
        self.update(&(s.len() as u64).to_le_bytes());
        self.update(s.as_bytes());
    }

    /// The hash of everything given, as 32 hexadecimal digits.
    pub(crate) fn hex(&self) -> String {
        let mut h = self.clone();
        if h.pending_len > 0 {
            let mut block = [0u8; 16];
            block[..h.pending_len].copy_from_slice(&h.pending[..h.pending_len]);
            h.block(&block);
        }
        let [a, c] = h.lanes;
        let a = fmix64(a ^ h.total_bytes);
        let c = fmix64(c ^ a.rotate_left(32));
        let a = fmix64(a ^ c);
        format!("{a:016x}{c:016x}")
    }
}

/// The hash of `bytes`.
pub(crate) fn hash_hex(bytes: &[u8]) -> String {
    let mut h = Hash128::default();
    h.update(bytes);
    h.hex()
}

/// The shared libraries mapped into this process (Linux: the files of `/proc/self/maps` named
/// `*.so` or `*.so.N`), sorted; empty where that is not known. Their code is part of a
/// verdict: the C library's `sin`, `exp` and `pow` give the model's numbers, and MuJoCo's
/// library the second engine's.
fn loaded_libraries() -> Vec<PathBuf> {
    let Ok(maps) = std::fs::read_to_string("/proc/self/maps") else {
        return Vec::new();
    };
    let mut libs: Vec<PathBuf> = maps
        .lines()
        .filter_map(|l| l.split_whitespace().nth(5))
        .filter(|p| p.starts_with('/'))
        .filter(|p| {
            let name = p.rsplit('/').next().unwrap_or("");
            name.ends_with(".so") || name.contains(".so.")
        })
        .map(PathBuf::from)
        .collect();
    libs.sort();
    libs.dedup();
    libs
}

/// The running build's identity for the key: version, features, and the hashes of the bytes of
/// the executable and of every shared library it runs with (a rebuilt binary, or another C
/// library under the same binary, never takes another build's verdicts).
fn build_id() -> std::result::Result<String, String> {
    let exe =
        std::env::current_exe().map_err(|e| format!("cannot locate cosim's executable: {e}"))?;
    let mut id = format!(
        "cosim {} features record={} mujoco={}",
        env!("CARGO_PKG_VERSION"),
        cfg!(feature = "record"),
        cfg!(feature = "mujoco"),
    );
    for file in std::iter::once(exe).chain(loaded_libraries()) {
        let bytes =
            std::fs::read(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))?;
        id.push_str(&format!("\n{} {}", file.display(), hash_hex(&bytes)));
    }
    Ok(id)
}

/// An entry's file name.
fn entry_name(key: &str) -> String {
    format!("{key}.json")
}

/// An opened cache folder: checked, created, and the build's identity taken.
#[derive(Debug)]
pub(crate) struct VerdictCache {
    dir: OutDir,
    /// The folder as given, for messages.
    shown: PathBuf,
    build: String,
    options: String,
}

impl VerdictCache {
    /// Opens the cache folder `dir` for a check with `options` (the command-line options that
    /// change a verdict, in words): the rules of every output folder ([`OutDir::check`]: a
    /// folder cosim wrote, or a new or empty one, unless `force`; never one of `inputs`), then
    /// created, and one this process may write into. A folder that fails is an input error
    /// naming it. Without a readable executable to key on, `Ok(None)` (with a warning): the
    /// check runs every scenario.
    pub(crate) fn open(
        dir: &Path,
        force: bool,
        inputs: &[&Path],
        options: String,
    ) -> Result<Option<VerdictCache>> {
        let unusable = |why: String| {
            Error::write(
                dir,
                format!(
                    "the cache folder is unusable: {why}; choose another --cache, or pass --no-cache"
                ),
            )
        };
        let out = OutDir::check(dir, Mode::Add, force, inputs)?;
        if let Some(i) = inputs
            .iter()
            .filter_map(|i| i.canonicalize().ok())
            .find(|i| i.starts_with(out.path()))
        {
            return Err(unusable(format!("it holds the input file {}", i.display())));
        }
        // The folders the probe creates are removed again until an entry is stored (`store`
        // creates them then): a check that fails leaves none behind.
        let created = out
            .path()
            .ancestors()
            .take_while(|a| !a.exists())
            .last()
            .map(Path::to_path_buf);
        std::fs::create_dir_all(out.path()).map_err(|e| unusable(e.to_string()))?;
        let usable = if !std::fs::metadata(out.path()).is_ok_and(|m| m.is_dir()) {
            Err(unusable("it is not a folder".into()))
        } else if !crate::os::may_change_folder(out.path()) {
            Err(unusable("no permission to write into it".into()))
        } else {
            Ok(())
        };
        if let Some(top) = &created {
            for folder in out.path().ancestors() {
                if std::fs::remove_dir(folder).is_err() || folder == top.as_path() {
                    break;
                }
            }
        }
        usable?;
        match build_id() {
            Ok(build) => Ok(Some(VerdictCache {
                dir: out,
                shown: dir.to_path_buf(),
                build,
                options,
            })),
            Err(why) => {
                crate::text::errln!(
                    "warning: the verdict cache is off ({why}): every scenario runs"
                );
                Ok(None)
            }
        }
    }

    /// The folder as given.
    pub(crate) fn shown(&self) -> &Path {
        &self.shown
    }

    /// The key of scenario `s`, or `None` when one of its input files cannot be read.
    pub(crate) fn key(&self, s: &Scenario) -> Option<String> {
        let mut h = Hash128::default();
        h.field(FORMAT);
        h.field(&self.build);
        h.field(&self.options);
        h.field(&s.path.display().to_string());
        for f in s.input_files() {
            let bytes = std::fs::read(&f).ok()?;
            h.field(&f.display().to_string());
            h.field(&hash_hex(&bytes));
        }
        h.field(&format!("{s:?}"));
        Some(h.hex())
    }

    /// The payload stored under `key`, if a whole, matching entry is there.
    pub(crate) fn load(&self, key: &str) -> Option<String> {
        let text = std::fs::read_to_string(self.dir.path().join(entry_name(key))).ok()?;
        let (hash, payload) = text.split_once('\n')?;
        let (stored_key, payload) = payload.split_once('\n')?;
        (stored_key == key && hash == hash_hex(payload.as_bytes())).then(|| payload.to_string())
    }

    /// Stores each `(key, payload)`, every entry renamed into place whole; a failure is a
    /// warning (the verdicts already stand; the next check reruns those scenarios).
    pub(crate) fn store(&self, entries: &[(String, String)]) {
        if entries.is_empty() {
            return;
        }
        let written = self.dir.add(|t| {
            for (key, payload) in entries {
                let text = format!("{}\n{key}\n{payload}", hash_hex(payload.as_bytes()));
                t.write(&entry_name(key), text)?;
            }
            Ok(())
        });
        if let Err(e) = written {
            crate::text::errln!("warning: the verdict cache was not updated: {e:#}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_os = "linux")]
    #[test]
    fn the_build_id_holds_the_executable_and_the_c_library_it_runs_with() {
        let libs = loaded_libraries();
        let is_libc = |l: &PathBuf| {
            l.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("libc."))
        };
        assert!(libs.iter().any(is_libc), "{libs:?}");
        let id = build_id().unwrap();
        let exe = std::env::current_exe().unwrap();
        assert!(id.contains(&exe.display().to_string()), "{id}");
        assert_eq!(id.lines().count(), 2 + libs.len(), "{id}");
    }

    #[test]
    fn the_hash_is_the_same_however_the_bytes_are_split_and_changes_with_any_one_byte() {
        let data: Vec<u8> = (0..1000u32).map(|i| (i * 7 + 3) as u8).collect();
        let whole = hash_hex(&data);
        for cut in [0, 1, 7, 15, 16, 17, 500, 999, 1000] {
            let mut h = Hash128::default();
            h.update(&data[..cut]);
            h.update(&data[cut..]);
            assert_eq!(h.hex(), whole, "cut at {cut}");
        }
        for i in [0, 1, 8, 15, 16, 500, 998, 999] {
            let mut changed = data.clone();
            changed[i] ^= 1;
            assert_ne!(hash_hex(&changed), whole, "byte {i}");
        }
        // A trailing zero byte is a different input.
        let mut longer = data.clone();
        longer.push(0);
        assert_ne!(hash_hex(&longer), whole);
        assert_ne!(hash_hex(b""), hash_hex(b"\0"));
        assert_eq!(whole.len(), 32);
    }
}
