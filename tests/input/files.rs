//! `aerie::input::read` takes regular files only, and says what a path is instead.

use aerie::input::{ReadError, read};
use std::path::Path;

#[test]
fn devices_folders_and_missing_files_are_refused() {
    assert!(matches!(
        read(Path::new("/dev/zero")),
        Err(ReadError::NotAFile {
            kind: "a character device",
            ..
        })
    ));
    assert!(matches!(
        read(Path::new("/")),
        Err(ReadError::NotAFile {
            kind: "a folder",
            ..
        })
    ));
    let missing = read(Path::new("/no/such/file")).unwrap_err();
    assert_eq!(missing.reason(), "no such file");
}
