//! The checked-in descriptions equal a regeneration, and the XML agrees with the variable table
//! the shared library answers to.

use fmu_build::{
    FmiVersion, checked_in_description, checked_in_path, described_files, interface_of,
};
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn examples() -> Vec<PathBuf> {
    described_files(&workspace().join("examples")).unwrap()
}

#[test]
fn checked_in_descriptions_match_regeneration() {
    let mut stale = Vec::new();
    for model in examples() {
        for v in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let path = checked_in_path(&workspace(), &model, v);
            let fresh = checked_in_description(&model, v).unwrap();
            if std::fs::read_to_string(&path).ok().as_deref() != Some(fresh.as_str()) {
                stale.push(path.display().to_string());
            }
        }
    }
    assert!(
        stale.is_empty(),
        "stale or missing (regenerate with `cargo run -p fmu-build -- --write-descriptions`): {stale:?}"
    );
}

/// Every variable of the table appears in the XML with its value reference, in order, and
/// nothing else does (the driveline models', the engine files' and the vehicle files').
#[test]
fn xml_value_references_agree_with_the_table() {
    for model_path in examples() {
        let table = interface_of(&model_path).unwrap().table;
        for v in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let xml = checked_in_description(&model_path, v).unwrap();
            let mut reader = quick_xml::Reader::from_str(&xml);
            let mut found: Vec<(String, u32)> = Vec::new();
            loop {
                match reader.read_event().unwrap() {
                    quick_xml::events::Event::Eof => break,
                    quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                        let mut name = None;
                        let mut vr = None;
                        let tag = e.name().as_ref().to_string();
                        if !matches!(tag.as_str(), "ScalarVariable" | "Float64" | "Int32") {
                            continue;
                        }
                        for a in e.attributes() {
                            let a = a.unwrap();
                            let value = a.value.to_string(); // names need no unescaping
                            match a.key.as_ref() {
                                "name" => name = Some(value),
                                "valueReference" => vr = Some(value.parse().unwrap()),
                                _ => {}
                            }
                        }
                        found.push((name.unwrap(), vr.unwrap()));
                    }
                    _ => {}
                }
            }
            let expected: Vec<(String, u32)> = table
                .variables
                .iter()
                .map(|x| (x.name.clone(), x.value_reference))
                .collect();
            assert_eq!(found, expected, "{} {:?}", model_path.display(), v);
            // Inputs, outputs and the physical parameters: never a handful.
            assert!(found.len() > 20, "{} variables only", found.len());
        }
    }
}
