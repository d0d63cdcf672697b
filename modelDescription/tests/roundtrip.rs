//! Write → read → equal, determinism, and golden files.
//!
//! Golden files live in `tests/golden/`. After an intended change of the
//! writer's output, regenerate them with
//! `UPDATE_GOLDEN=1 cargo test -p model-description --test roundtrip`
//! and review the diff (they must stay valid FMI 2.0, e.g. against the XSD).

mod common;

use std::path::PathBuf;

use model_description::*;

fn check_golden(name: &str, xml: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    if std::env::var_os("UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        std::fs::write(&path, xml).unwrap();
    }
    let golden = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run with UPDATE_GOLDEN=1 to create it)",
            path.display()
        )
    });
    if golden != xml {
        let line = golden.lines().zip(xml.lines()).position(|(a, b)| a != b);
        panic!(
            "{} differs from the writer's output (first differing line: {:?}); rerun with UPDATE_GOLDEN=1 after review",
            path.display(),
            line.map(|l| l + 1)
        );
    }
}

#[test]
fn rich_is_valid() {
    let problems = validate(&common::rich());
    assert!(problems.is_empty(), "{problems:#?}");
    let problems = validate(&common::rich_with_model_exchange());
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn round_trip_is_lossless() {
    for md in [common::rich(), common::rich_with_model_exchange()] {
        let xml = to_xml(&md);
        let back = from_xml(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
        assert_eq!(back, md);
        assert_eq!(to_xml(&back), xml, "write(read(write(x))) == write(x)");
    }
}

#[test]
fn reals_round_trip_bit_exactly() {
    let values = [
        0.1,
        1e-7,
        1e-300,
        6356766.0,
        -0.0,
        5e-324,
        f64::MAX,
        f64::MIN_POSITIVE,
        1.0 / 3.0,
        57.29577951308232,
        f64::INFINITY,
        f64::NEG_INFINITY,
        123456789012345680000.0,
    ];
    let mut md = common::rich();
    for (i, &x) in values.iter().enumerate() {
        md.model_variables.push(common::real(
            &format!("extra[{}]", i + 1),
            100 + i as u32,
            Causality::Parameter,
            Variability::Fixed,
            RealVariable {
                start: Some(x),
                ..Default::default()
            },
        ));
    }
    md.model_variables.push(common::real(
        "nan",
        200,
        Causality::Parameter,
        Variability::Fixed,
        RealVariable {
            start: Some(f64::NAN),
            ..Default::default()
        },
    ));
    let xml = to_xml(&md);
    assert!(
        xml.contains("start=\"6356766\""),
        "integral reals are written without .0"
    );
    assert!(xml.contains("start=\"1e-300\""));
    assert!(
        xml.contains("max=\"INF\"")
            && xml.contains("start=\"-INF\"")
            && xml.contains("start=\"NaN\"")
    );
    let back = from_xml(&xml).unwrap();
    let n = common::rich().model_variables.len();
    for (i, &x) in values.iter().enumerate() {
        match &back.model_variables[n + i].kind {
            VariableKind::Real(r) => assert_eq!(r.start.unwrap().to_bits(), x.to_bits(), "{x:?}"),
            _ => unreachable!(),
        }
    }
    match &back.model_variables.last().unwrap().kind {
        VariableKind::Real(r) => assert!(r.start.unwrap().is_nan()),
        _ => unreachable!(),
    }
}

#[test]
fn writing_is_deterministic() {
    assert_eq!(to_xml(&common::rich()), to_xml(&common::rich()));
    assert_eq!(
        interface_guid(&common::rich()),
        interface_guid(&common::rich())
    );
}

#[test]
fn defaults_are_omitted_and_true_flags_written() {
    let xml = to_xml(&common::rich());
    assert!(xml.starts_with(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\""
    ));
    assert!(xml.ends_with("</fmiModelDescription>\n"));
    for absent in [
        "needsExecutionTool",
        "reinit",
        "causality=\"local\"",
        "variability=\"continuous\"",
        "canRunAsynchronuously",
        "offset=\"0\"",
        "factor=\"1\"",
    ] {
        assert!(!xml.contains(absent), "{absent} should be omitted");
    }
    for present in [
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canGetAndSetFMUstate=\"true\"",
        "dependencies=\"\"",
        "maxOutputDerivativeOrder=\"1\"",
    ] {
        assert!(xml.contains(present), "{present} should be written");
    }
    assert!(xml.contains(
        "description=\"line one&#10;line two&#9;and a tab; &lt;tag&gt; &amp; &quot;quotes&quot;\""
    ));
}

#[test]
fn empty_model_structure_is_written() {
    let mut md = common::rich();
    md.model_structure = ModelStructure::default();
    let xml = to_xml(&md);
    assert!(xml.contains("\n  <ModelStructure/>\n"), "{xml}");
    assert_eq!(from_xml(&xml).unwrap(), md);
}

#[test]
fn golden_rich() {
    check_golden("rich.xml", &to_xml(&common::rich()));
}

#[test]
fn golden_model_exchange() {
    check_golden(
        "model_exchange.xml",
        &to_xml(&common::rich_with_model_exchange()),
    );
}
