//! Output is never half-written and never lands on what it must not: for
//! any bytes and any state of the target (absent, a file, a read-only file,
//! a directory, a FIFO, a link to a file, a link to nothing), `write_atomic`
//! either writes exactly the bytes or fails leaving the target as it was,
//! and no temporary file stays behind (docs/reliability.md).

use std::fs;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use skyband_image::{write_atomic, ImageError, Refusal};

#[derive(Clone, Copy, Debug)]
enum Target {
    Absent,
    File,
    ReadOnly,
    Directory,
    Fifo,
    LinkToFile,
    DanglingLink,
}

fn target() -> impl Strategy<Value = Target> {
    prop_oneof![
        Just(Target::Absent),
        Just(Target::File),
        Just(Target::ReadOnly),
        Just(Target::Directory),
        Just(Target::Fifo),
        Just(Target::LinkToFile),
        Just(Target::DanglingLink),
    ]
}

/// Sets up `dir/out.csv` as `t`; returns the file whose content must change
/// (for a link: the file it points to).
fn make(dir: &Path, t: Target, old: &[u8]) -> PathBuf {
    let out = dir.join("out.csv");
    let real = dir.join("real.csv");
    match t {
        Target::Absent => {}
        Target::File => fs::write(&out, old).unwrap(),
        Target::ReadOnly => {
            fs::write(&out, old).unwrap();
            fs::set_permissions(&out, fs::Permissions::from_mode(0o444)).unwrap();
        }
        Target::Directory => fs::create_dir(&out).unwrap(),
        Target::Fifo => {
            let made = std::process::Command::new("mkfifo").arg(&out).status();
            assert!(made.unwrap().success());
        }
        Target::LinkToFile => {
            fs::write(&real, old).unwrap();
            std::os::unix::fs::symlink(&real, &out).unwrap();
            return real;
        }
        Target::DanglingLink => std::os::unix::fs::symlink(dir.join("gone.csv"), &out).unwrap(),
    }
    out
}

fn refusal(t: Target) -> Refusal {
    match t {
        Target::ReadOnly => Refusal::ReadOnly,
        Target::Directory => Refusal::Directory,
        Target::Fifo => Refusal::Fifo,
        _ => Refusal::DanglingLink,
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 300,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn writes_all_or_nothing(
        t in target(),
        old in prop::collection::vec(any::<u8>(), 0..64),
        new in prop::collection::vec(any::<u8>(), 0..4096),
    ) {
        let dir = tempfile::Builder::new().prefix("sb-atomic").tempdir().unwrap();
        let changed = make(dir.path(), t, &old);
        let out = dir.path().join("out.csv");
        let result = write_atomic(&out, &new);
        if let Target::Absent | Target::File | Target::LinkToFile = t {
            prop_assert!(result.is_ok(), "{:?}", result);
            prop_assert_eq!(fs::read(&changed).unwrap(), new);
        } else {
            let e = result.unwrap_err();
            let expected = refusal(t);
            prop_assert!(
                matches!(&e, ImageError::Refused { reason, .. } if *reason == expected),
                "{:?}",
                e
            );
            prop_assert_eq!(e.path(), out.as_path());
            let meta = fs::symlink_metadata(&out).unwrap();
            match t {
                Target::ReadOnly => {
                    prop_assert_eq!(fs::read(&out).unwrap(), old);
                    prop_assert_eq!(meta.permissions().mode() & 0o777, 0o444);
                }
                Target::Directory => prop_assert!(meta.is_dir()),
                Target::Fifo => prop_assert!(meta.file_type().is_fifo()),
                _ => prop_assert!(meta.file_type().is_symlink()),
            }
        }
        if let Target::LinkToFile = t {
            prop_assert!(fs::symlink_metadata(&out).unwrap().file_type().is_symlink());
        }
        for entry in fs::read_dir(dir.path()).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            prop_assert!(!name.ends_with(".tmp"), "left {}", name);
        }
    }
}
