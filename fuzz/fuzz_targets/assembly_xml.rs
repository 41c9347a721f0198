//! Feeds arbitrary text to the assembly plan (XML) reader, with and without a list of known
//! parts: it must answer with a plan or an error, never panic; a plan it accepts must write out
//! and read back equal.
#![no_main]

use aerie::assembly::xml;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let parts: Vec<String> = ["A", "B", "C", "Box001"].map(String::from).to_vec();
    let _ = xml::from_xml(&text, "fuzz.xml", Some(&parts)).map_err(|e| format!("{e}"));
    if let Ok(plan) = xml::from_xml(&text, "fuzz.xml", None) {
        let written = xml::to_xml(&plan);
        let again = xml::from_xml(&written, "again.xml", None).expect("written XML reads back");
        assert_eq!(again, plan, "the written plan reads back differently");
    }
});
