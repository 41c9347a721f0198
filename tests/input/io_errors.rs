//! The I/O failures of every stage, typed: the operating system's error kept as the error's
//! source (`input::OsError`: its kind and text), and each way an output cannot be written its
//! own variant.

use aerie::input::{OsError, ReadError, read};
use aerie::output::{OutputError, Outputs};
use aerie::scene::SceneError;
use std::error::Error as _;
use std::path::Path;

#[test]
fn an_input_the_system_refuses_keeps_the_system_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("f.txt");
    std::fs::write(&file, "x").unwrap();
    // a file used as a folder: the system says "Not a directory"
    let e = read(&file.join("inside")).unwrap_err();
    let ReadError::Io { error, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(error.kind(), std::io::ErrorKind::NotADirectory);
    assert_eq!(error.io().raw_os_error(), Some(20));
    let source = e.source().expect("the system's error as the source");
    assert_eq!(source.to_string(), error.to_string());
    assert!(e.to_string().ends_with(&error.to_string()), "{e}");
    // equal when kind and text are
    let again = OsError::from(std::io::Error::from_raw_os_error(20));
    assert_eq!(error, &again);
}

#[test]
fn a_scene_that_cannot_be_read_keeps_why() {
    let e = aerie::scene::load(Path::new("/no/such/scene.toml")).unwrap_err();
    let SceneError::Io { error, .. } = &e else {
        panic!("{e:?}")
    };
    assert!(matches!(error, ReadError::Missing { .. }), "{error:?}");
    assert_eq!(e.to_string(), "/no/such/scene.toml: no such file");
    assert!(e.source().is_some());
}

#[test]
fn each_output_that_cannot_be_written_is_its_own_variant() {
    let dir = tempfile::tempdir().unwrap();
    let mut out = Outputs::new(Vec::<&Path>::new());
    assert!(matches!(
        out.claim(dir.path()),
        Err(OutputError::IsAFolder { .. })
    ));
    assert!(matches!(
        out.claim(Path::new("/")),
        Err(OutputError::NotAFileName { .. })
    ));
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    let e = out.claim(&a).unwrap_err();
    assert!(matches!(e, OutputError::LinkLoop { max: 40, .. }), "{e:?}");
    let missing = dir.path().join("no/such/folder/x.txt");
    let slot = out.claim(&missing).unwrap();
    out.set(slot, "text");
    let e = out.commit().unwrap_err();
    let OutputError::NoFolder { folder, .. } = &e else {
        panic!("{e:?}")
    };
    assert!(folder.ends_with("no/such/folder"), "{folder}");
    assert!(e.to_string().contains("does not exist"), "{e}");
}
