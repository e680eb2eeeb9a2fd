//! `ControllerConfig`: the integer codes defined once, and errors that name the field relative
//! to the configuration (the caller adds its own prefix, or maps the bare field).

use exo_control::{ControlError, ControllerConfig, ObserverKind, PhiKind, SwitchingKind};
use exo_model::{ClosedFormArm, ModelVariant, PaperConstants};

fn read(rel: &str) -> String {
    let path = format!("{}/../../{rel}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The 4.1 scenario's controller tables, with `edit` applied to the TOML table first.
fn config_41(edit: impl FnOnce(&mut toml::Table)) -> Result<ControllerConfig, toml::de::Error> {
    let mut table: toml::Table =
        toml::from_str(&read("models/scenarios/4.1-fixed-time-tracking.toml")).expect("TOML");
    edit(&mut table);
    table.try_into()
}

fn nominal() -> ClosedFormArm {
    let constants =
        PaperConstants::from_toml_str(&read("models/constants/paper.toml")).expect("constants");
    ClosedFormArm::new(ModelVariant::Corrected, &constants)
}

#[test]
fn each_code_reads_back_to_its_kind_and_no_other_code_reads() {
    for k in ObserverKind::ALL {
        assert_eq!(ObserverKind::from_code(k.code()), Some(k));
    }
    for k in SwitchingKind::ALL {
        assert_eq!(SwitchingKind::from_code(k.code()), Some(k));
    }
    for k in PhiKind::ALL {
        assert_eq!(PhiKind::from_code(k.code()), Some(k));
    }
    // The codes are 0..n, so -1 and n name nothing.
    assert_eq!(ObserverKind::from_code(-1), None);
    assert_eq!(ObserverKind::from_code(3), None);
    assert_eq!(SwitchingKind::from_code(4), None);
    assert_eq!(PhiKind::from_code(2), None);
    // The codes the FMU's parameter descriptions have always documented.
    assert_eq!(ObserverKind::FixedTime.code(), 1);
    assert_eq!(SwitchingKind::SuperTwisting.code(), 2);
    assert_eq!(SwitchingKind::Implicit.code(), 3);
    assert_eq!(PhiKind::Smoothed.code(), 1);
}

#[test]
fn the_41_tables_build_the_ntsmc_with_its_bounds() {
    let config = config_41(|_| {}).expect("the 4.1 tables parse as a configuration");
    let law = config.build(nominal()).expect("Table 1 is valid");
    assert!(law.as_ntsmc().is_some());
    assert!(config.bounds().expect("g > 4 L").is_some());
}

#[test]
fn errors_name_the_table_and_the_bare_field() {
    let config = config_41(|t| {
        t["controller"]["n2"] = toml::Value::Integer(4);
    })
    .expect("parses");
    let e = config.build(nominal()).expect_err("n2 = 4 is even");
    assert!(e.to_string().contains("`controller.n2`"), "{e}");
    assert_eq!(e.field(), Some("n2"), "the FMU's parameter name");

    let config = config_41(|t| {
        t.insert("variant".into(), toml::toml! { phi = "smoothed" }.into());
    })
    .expect("parses");
    let e = config.build(nominal()).expect_err("phi_epsilon is missing");
    assert!(e.to_string().contains("`variant.phi_epsilon`"), "{e}");
    assert_eq!(e.field(), Some("phi_epsilon"));

    let config = config_41(|t| {
        t["observer"]
            .as_table_mut()
            .expect("a table")
            .remove("fixed_time");
    })
    .expect("parses");
    match config.build(nominal()) {
        Err(e @ ControlError::MissingTable { .. }) => assert_eq!(
            e.to_string(),
            "missing table `[observer.fixed_time]`, required because observer.kind = \"fixed_time\""
        ),
        other => panic!("expected a missing table, got {other:?}"),
    }
}
