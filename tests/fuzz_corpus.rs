//! The fuzz targets on stable Rust: every seed (`fuzz/corpus/<target>/`) and every input that
//! once crashed (`fuzz/regressions/<target>/`) is replayed through `fuzz/harness.rs`, then a
//! seeded mutation loop runs a fixed number of mutants of the seeds (bit flips, byte
//! insertions and deletions, splices of the tokens that broke loaders before, truncations), so
//! that a new panic fails CI. `NYQUIST_FUZZ_SEED` and `NYQUIST_FUZZ_MUTANTS` choose another
//! seed and count. A panicking input is written to `target/fuzz-failures/` and named.

#[path = "../fuzz/harness.rs"]
mod harness;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// Tokens worth splicing in: numbers that are not finite or too large, keywords with too few
/// values, separators, a byte-order mark and a Latin-1 byte.
const TOKENS: &[&[u8]] = &[
    b"nan",
    b"inf",
    b"-inf",
    b"1e19",
    b"-1",
    b"0",
    b"4294967295",
    b"1e-45",
    b"Kd",
    b"Ka 0",
    b"Ks",
    b"Ns",
    b"illum",
    b"newmtl",
    b"map_Kd",
    b"mtllib m.mtl",
    b"usemtl a",
    b"v",
    b"vt",
    b"vn",
    b"f",
    b"f 1 2 3",
    b"f -1 -2 -3",
    b"/",
    b"//",
    b"\n",
    b"\r\n",
    b" ",
    b"\0",
    b"\xEF\xBB\xBF",
    b"\xE9",
    b"#",
    b"[",
    b"]",
    b"=",
    b"\"",
    b"[[object]]",
    b"[render]",
    b"[camera]",
    b"size = 100000",
    b"samples = 16",
    b"width = 16384",
    b"\xFF\xFF\xFF\x7F",
];

/// splitmix64.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// One to four mutations of `input`.
fn mutate(input: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..=rng.below(4) {
        let at = rng.below(v.len() + 1);
        match rng.below(6) {
            0 if !v.is_empty() => {
                let i = at.min(v.len() - 1);
                v[i] ^= 1 << rng.below(8);
            }
            1 => v.insert(at, rng.next() as u8),
            2 if !v.is_empty() => {
                let end = (at + 1 + rng.below(8)).min(v.len());
                v.drain(at.min(end)..end);
            }
            3 | 4 => {
                let t = TOKENS[rng.below(TOKENS.len())];
                v.splice(at..at, t.iter().copied());
            }
            _ => v.truncate(at),
        }
    }
    v
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(Result::ok).map(|e| e.path()).collect())
        .unwrap_or_default();
    out.sort();
    out
}

/// Run `f` on `input`; on a panic, keep the input and fail naming it.
fn run(target: &str, f: fn(&[u8]), input: &[u8], what: &str) {
    if catch_unwind(AssertUnwindSafe(|| f(input))).is_err() {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("../fuzz-failures");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{target}-{}", what.replace(['/', ' '], "_")));
        std::fs::write(&path, input).unwrap();
        panic!(
            "fuzz target {target} panicked on {what}; the input is {}",
            path.display()
        );
    }
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn the_corpus_and_its_mutants_never_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let seed = env_u64("NYQUIST_FUZZ_SEED", 22);
    let mutants = env_u64("NYQUIST_FUZZ_MUTANTS", 1000) as usize;
    for (target, f) in harness::TARGETS {
        let seeds: Vec<Vec<u8>> = files(&root.join("corpus").join(target))
            .iter()
            .map(|p| std::fs::read(p).unwrap())
            .collect();
        assert!(!seeds.is_empty(), "fuzz/corpus/{target} has no seed");
        for (i, s) in seeds.iter().enumerate() {
            run(target, f, s, &format!("seed {i}"));
        }
        for p in files(&root.join("regressions").join(target)) {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            run(target, f, &std::fs::read(&p).unwrap(), &name);
        }
        let mut rng = Rng(seed ^ target.len() as u64);
        for i in 0..mutants {
            let input = mutate(&seeds[rng.below(seeds.len())], &mut rng);
            run(target, f, &input, &format!("mutant {i} of seed {seed}"));
        }
    }
}

#[test]
fn mutants_differ_from_their_seed() {
    let mut rng = Rng(1);
    let seed = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let changed = (0..100).filter(|_| mutate(seed, &mut rng) != seed).count();
    assert!(changed > 90, "{changed} of 100 mutants changed");
}
