//! Shares of a batch for many machines: `--shard K/N` keeps the files whose key hashes to
//! share K of N.
//!
//! The key of a file is its path relative to the PATH it was found under (a file named
//! directly: its file name), with `/` between components on every system, and the hash is
//! FNV-1a 64 over the key's UTF-8 bytes (written here, so its value is fixed by this code and
//! not by a standard library's randomized or unspecified hasher). A file's share depends on
//! its own key only: the N shares are disjoint and together the whole batch, every machine
//! computes the same ones, and adding or removing a file moves no other file.

use std::fmt;
use std::path::{Component, Path};
use std::str::FromStr;

/// Share `k` of `n` (1-based: `1 <= k <= n`), as `--shard K/N` writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    k: u32,
    n: u32,
}

impl Shard {
    /// The one share that holds every file (`1/1`).
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Share `k` of `n`; `None` unless `1 <= k <= n`.
    pub fn new(k: u32, n: u32) -> Option<Shard> {
        (k >= 1 && k <= n).then_some(Shard { k, n })
    }

    /// Which share this is, from 1.
    pub fn index(self) -> u32 {
        self.k
    }

    /// How many shares there are.
    pub fn count(self) -> u32 {
        self.n
    }

    /// Whether the file whose key is `rel` (its path relative to its PATH) is in this share.
    pub fn contains(self, rel: &Path) -> bool {
        share_of(rel, self.n) == self.k
    }
}

/// The share (1 to `n`) the file with key `rel` falls in; `n` is at least 1.
pub fn share_of(rel: &Path, n: u32) -> u32 {
    let n = u64::from(n.max(1));
    // The remainder is below n <= u32::MAX, so the conversion cannot fail.
    u32::try_from(fnv1a64(key(rel).as_bytes()) % n).unwrap_or(0) + 1
}

/// A relative path as the shard key: its normal components joined by `/` (`.` dropped), so
/// `chars\walk.glb` on Windows and `chars/walk.glb` elsewhere are one key.
fn key(rel: &Path) -> String {
    let mut out = String::new();
    for c in rel.components() {
        let part = match c {
            Component::Normal(s) => s.to_string_lossy(),
            Component::ParentDir => "..".into(),
            Component::CurDir | Component::RootDir | Component::Prefix(_) => continue,
        };
        if !out.is_empty() {
            out.push('/');
        }
        out.push_str(&part);
    }
    out
}

/// FNV-1a, 64 bits: offset basis 0xcbf29ce484222325, prime 0x100000001b3.
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl Default for Shard {
    /// The whole batch ([`Shard::ALL`]).
    fn default() -> Self {
        Shard::ALL
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `K/N` with whole numbers `1 <= K <= N`.
    fn from_str(s: &str) -> Result<Shard, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("expected K/N (share K of N machines), e.g. 2/4, not {s:?}"))?;
        let number = |t: &str, what: &str| {
            t.trim()
                .parse::<u32>()
                .map_err(|_| format!("{what} in K/N must be a whole number, not {t:?}"))
        };
        let (k, n) = (number(k, "K")?, number(n, "N")?);
        if n == 0 {
            return Err("N in K/N must be at least 1".into());
        }
        Shard::new(k, n).ok_or_else(|| format!("K in K/N must be 1 to {n}, not {k}"))
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_gives_the_published_values() {
        // The FNV test vectors (Fowler, Noll, Vo): "", "a", "foobar".
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn a_spec_is_k_of_n_with_k_from_1_to_n() {
        assert_eq!("2/4".parse::<Shard>(), Ok(Shard { k: 2, n: 4 }));
        assert_eq!(" 1 / 1 ".parse::<Shard>(), Ok(Shard::ALL));
        assert_eq!(
            "3/3".parse::<Shard>().map(|s| s.to_string()),
            Ok("3/3".into())
        );
        for (bad, says) in [
            ("0/4", "K in K/N must be 1 to 4, not 0"),
            ("5/4", "K in K/N must be 1 to 4, not 5"),
            ("1/0", "N in K/N must be at least 1"),
            ("2", "expected K/N"),
            ("a/4", "K in K/N must be a whole number"),
            ("1/-4", "N in K/N must be a whole number"),
            ("1/4/2", "N in K/N must be a whole number"),
        ] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn the_key_is_the_same_whatever_the_separator_style() {
        assert_eq!(key(Path::new("chars/walk.glb")), "chars/walk.glb");
        assert_eq!(key(Path::new("./chars//walk.glb")), "chars/walk.glb");
        assert_eq!(key(Path::new("../walk.glb")), "../walk.glb");
    }

    #[test]
    fn every_key_is_in_exactly_one_share() {
        for n in 1..=8 {
            for i in 0..200 {
                let rel = format!("d{}/f{i}.glb", i % 7);
                let holders: Vec<u32> = (1..=n)
                    .filter(|&k| Shard::new(k, n).is_some_and(|s| s.contains(Path::new(&rel))))
                    .collect();
                assert_eq!(holders.len(), 1, "{rel} of {n}: {holders:?}");
            }
        }
    }
}
