//! The PointMass interface is public API: its generated modelDescription is
//! compared byte for byte with a reviewed golden file, so that a change of a
//! name, unit, causality, start value or value reference is a visible diff.
//! After an intended change: `UPDATE_GOLDEN=1 cargo test -p point-mass --test interface`
//! and review the diff of `tests/golden/PointMass.xml`.

use fmu_core::model_description::{self as md, validate};
use fmu_core::Declaration;
use point_mass::PointMass;
use std::path::PathBuf;

#[test]
fn generated_description_matches_the_golden_file() {
    let decl = Declaration::<PointMass>::new();
    let xml = md::to_xml(&decl.description);
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/PointMass.xml");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &xml).unwrap();
    }
    let golden = std::fs::read_to_string(&path).expect("golden file (UPDATE_GOLDEN=1 to create)");
    assert!(
        xml == golden,
        "generated modelDescription differs from {}",
        path.display()
    );
}

#[test]
fn generated_description_is_valid_and_complete() {
    let decl = Declaration::<PointMass>::new();
    let problems = validate::validate(&decl.description);
    assert!(problems.is_empty(), "{problems:#?}");
    assert!(fmu_core::description::declaration_problems(&decl).is_empty());
    // No output depends directly on an input: no algebraic loop in a master.
    for o in &decl.description.model_structure.outputs {
        assert_eq!(
            o.dependencies.as_deref(),
            Some(&[][..]),
            "output {}",
            o.index
        );
    }
    let by_name = |n: &str| {
        decl.description
            .model_variables
            .iter()
            .find(|v| v.name == n)
            .unwrap()
    };
    for n in ["trimAlpha", "trimThrust"] {
        assert_eq!(by_name(n).causality, md::Causality::CalculatedParameter);
    }
    // Display units asked for by the issue: deg for angles, ft for altitude, kt for speeds.
    let display = |n: &str| match &by_name(n).kind {
        md::VariableKind::Real(r) => r.display_unit.clone(),
        _ => None,
    };
    assert_eq!(display("flightPathAngle").as_deref(), Some("deg"));
    assert_eq!(display("altitude").as_deref(), Some("ft"));
    assert_eq!(display("trueAirspeed").as_deref(), Some("kt"));
    assert_eq!(display("calibratedAirspeed").as_deref(), Some("kt"));
}
