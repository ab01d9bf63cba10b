//! A structured mutation fuzzer on stable Rust (cargo-fuzz needs a nightly
//! toolchain): proptest picks a seed input from a corpus (the repository's
//! examples and the tests' bad inputs) and a list of mutations (bit flips,
//! truncations, deletions, duplicated lines, insertions of tokens that
//! matter to the formats), and a target checks its invariants on the
//! result. A panic anywhere is a failure, reported with the smallest
//! mutation proptest finds.
//!
//! Cases per target: [`cases`] (`SKYBAND_FUZZ_CASES` for longer runs,
//! `PROPTEST_RNG_SEED` to repeat a run; `docs/reliability.md`). Failures are not persisted to files; every
//! crash found becomes a regression test in `tests/fuzz_parsers.rs`.
//!
//! A new reader (the EPW weather reader, when it lands) plugs in as
//! another target: a corpus of its files, [`TOKENS`] (or its own), and a
//! function from bytes to `Result<_, E>` whose error names the file and
//! line; see `epw_hook` in `tests/fuzz_parsers.rs`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

/// Tokens inserted by mutations: the formats' syntax, numbers at and beyond
/// the edges of their ranges, sizes that ask for too much, odd characters.
pub const TOKENS: &[&str] = &[
    "[",
    "]",
    "[[",
    "]]",
    "=",
    "\"",
    "'",
    ",",
    ".",
    "-",
    "#",
    "\n",
    "\r\n",
    "\t",
    " ",
    "\0",
    "\u{feff}",
    "é",
    "\u{202e}",
    "{",
    "}",
    "[sky]",
    "[sun]",
    "[[mesh]]",
    "[[grid]]",
    "[[box]]",
    "[[polygon]]",
    "[camera]",
    "[render]",
    "[settings]",
    "[site]",
    "[materials.x]",
    "model = \"cie-general\"",
    "type = 17",
    "file = \"/dev/zero\"",
    "file = \"..\"",
    "file = \"\"",
    "points = \"p.csv\"",
    "material = \"nope\"",
    "spacing = 1e-9",
    "size = [1e9, 1e9]",
    "width = 65535",
    "height = 65535",
    "patch_size = 1e-9",
    "bands = 65536",
    "refinement_depth = 20",
    "0",
    "-0",
    "1",
    "-1",
    "1e308",
    "1e309",
    "-1e309",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "4294967296",
    "9223372036854775808",
    "0x10",
    "1_0",
    "true",
    "1979-05-27T07:32:00Z",
    "v",
    "f",
    "f 1 2 3",
    "f -1 -2 -3",
    "f 0 0 0",
    "f 1/1/1 2//2 3",
    "f 99999999999 1 2",
    "v 1e308 1e308 0",
    "v nan 0 0",
    "vt 0 0",
    "vn 0 0 1",
    "usemtl",
    "usemtl x",
    "mtllib a.mtl",
    "g",
    "o",
    "l 1 2",
    "p 1",
    "s off",
    "\\",
    "x,y,z,nx,ny,nz",
    "0,0,0,0,0,0",
    "1,2,3,0,0,1",
    "\"a,b\"",
    "\"\"\"",
];

/// One edit of an input.
#[derive(Clone, Debug)]
pub enum Mutation {
    /// Flips bit `bit` of the byte at `at` (positions wrap around the input).
    Flip { at: usize, bit: u8 },
    /// Cuts the input at `at`.
    Truncate { at: usize },
    /// Inserts `TOKENS[token]` at `at`.
    Insert { at: usize, token: usize },
    /// Removes up to `len` bytes from `at`.
    Delete { at: usize, len: usize },
    /// Repeats the line around `at`.
    DuplicateLine { at: usize },
    /// Replaces the byte at `at` by `byte`.
    Set { at: usize, byte: u8 },
}

impl Mutation {
    pub fn apply(&self, input: &mut Vec<u8>) {
        let n = input.len();
        let pos = |at: usize| if n == 0 { 0 } else { at % (n + 1) };
        match *self {
            Mutation::Flip { at, bit } if n > 0 => input[at % n] ^= 1 << (bit % 8),
            Mutation::Set { at, byte } if n > 0 => input[at % n] = byte,
            Mutation::Truncate { at } => input.truncate(pos(at)),
            Mutation::Insert { at, token } => {
                let at = pos(at);
                let t = TOKENS[token % TOKENS.len()].as_bytes();
                input.splice(at..at, t.iter().copied());
            }
            Mutation::Delete { at, len } => {
                let at = pos(at).min(n);
                let end = (at + len).min(n);
                input.drain(at..end);
            }
            Mutation::DuplicateLine { at } => {
                let at = pos(at).min(n);
                let start = input[..at]
                    .iter()
                    .rposition(|&b| b == b'\n')
                    .map_or(0, |i| i + 1);
                let end = input[at..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(n, |i| at + i + 1);
                let line = input[start..end].to_vec();
                input.splice(end..end, line);
            }
            _ => {}
        }
    }
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => (any::<usize>(), any::<u8>()).prop_map(|(at, bit)| Mutation::Flip { at, bit }),
        1 => any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        5 => (any::<usize>(), any::<usize>()).prop_map(|(at, token)| Mutation::Insert { at, token }),
        2 => (any::<usize>(), 1usize..32).prop_map(|(at, len)| Mutation::Delete { at, len }),
        1 => any::<usize>().prop_map(|at| Mutation::DuplicateLine { at }),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::Set { at, byte }),
    ]
}

/// A seed of the corpus: its name (for reports) and bytes.
#[derive(Clone, Debug)]
pub struct Seed {
    pub name: String,
    pub bytes: Vec<u8>,
}

/// Cases of a target: `SKYBAND_FUZZ_CASES`, else the target's default
/// (chosen for about ten seconds each in a release build on one core).
pub fn cases(default: u32) -> u32 {
    std::env::var("SKYBAND_FUZZ_CASES")
        .ok()
        .and_then(|v| v.trim().replace('_', "").parse().ok())
        .unwrap_or(default)
}

/// Runs `target` on mutations of the seeds; panics (with the input) on the
/// first case whose invariants fail or that panics.
pub fn fuzz(
    what: &str,
    default_cases: u32,
    seeds: &[Seed],
    target: impl Fn(&[u8]) -> Result<(), String>,
) {
    assert!(!seeds.is_empty(), "{what}: empty corpus");
    let cases = cases(default_cases);
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let strategy = (0..seeds.len(), prop::collection::vec(mutation(), 0..8));
    let started = std::time::Instant::now();
    let result = runner.run(&strategy, |(seed, mutations)| {
        let mut input = seeds[seed].bytes.clone();
        for m in &mutations {
            m.apply(&mut input);
        }
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| target(&input)));
        match outcome {
            Ok(Ok(())) => Ok(()),
            Ok(Err(broken)) => Err(TestCaseError::fail(format!(
                "{broken}\nseed {}, input {:?}",
                seeds[seed].name,
                String::from_utf8_lossy(&input)
            ))),
            Err(_) => Err(TestCaseError::fail(format!(
                "panic; seed {}, input {:?}",
                seeds[seed].name,
                String::from_utf8_lossy(&input)
            ))),
        }
    });
    eprintln!(
        "fuzz {what}: {cases} cases in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("fuzz {what}: {e}");
    }
}

/// The repository's root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The files under `examples/` whose names end in `ext`, as seeds (their
/// text passed through `edit`).
pub fn example_seeds(ext: &str, edit: impl Fn(&str) -> String) -> Vec<(PathBuf, Seed)> {
    let mut out = Vec::new();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(repo().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    for dir in dirs {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == ext))
            .collect();
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).unwrap();
            out.push((
                dir.clone(),
                Seed {
                    name: f.strip_prefix(repo()).unwrap_or(&f).display().to_string(),
                    bytes: edit(&text).into_bytes(),
                },
            ));
        }
    }
    out
}

/// Seeds from literal texts.
pub fn literal_seeds(name: &str, texts: &[&str]) -> Vec<Seed> {
    texts
        .iter()
        .enumerate()
        .map(|(i, t)| Seed {
            name: format!("{name}[{i}]"),
            bytes: t.as_bytes().to_vec(),
        })
        .collect()
}

/// `Ok` when `line` is a 1-based line of `input` (or just past its end).
pub fn check_line(line: usize, input: &[u8], what: &str) -> Result<(), String> {
    let lines = input.split(|&b| b == b'\n').count();
    if line >= 1 && line <= lines + 1 {
        Ok(())
    } else {
        Err(format!(
            "{what}: line {line} is not a line of the input ({lines} lines)"
        ))
    }
}
