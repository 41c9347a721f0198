//! Feeds arbitrary text to the scene reader: it must answer with a scene or an error (with its
//! file:line:column rendered), never panic or hang. Mesh paths resolve in an empty folder, so
//! only missing files and absolute paths are reached.
#![no_main]

use aerie::scene;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let dir = std::env::temp_dir().join("aerie-fuzz-scene-empty");
    if let Err(e) = scene::parse(&text, "fuzz.toml", &dir) {
        let _ = format!("{e}");
        let _ = format!("{:?}", miette::Report::new(e));
    }
});
