//! A rich, valid model description using every element of the schema.
#![allow(dead_code)]

use model_description::*;

pub fn real(name: &str, vr: u32, c: Causality, v: Variability, r: RealVariable) -> ScalarVariable {
    var(name, vr, c, v, None, VariableKind::Real(r))
}

pub fn var(
    name: &str,
    vr: u32,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    kind: VariableKind,
) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: None,
        causality,
        variability,
        initial,
        can_handle_multiple_set_per_time_instant: None,
        kind,
    }
}

fn unit(name: &str, base: BaseUnit, display: &[(&str, f64, f64)]) -> Unit {
    Unit {
        name: name.into(),
        base_unit: Some(base),
        display_units: display
            .iter()
            .map(|&(n, factor, offset)| DisplayUnit {
                name: n.into(),
                factor,
                offset,
            })
            .collect(),
    }
}

fn unknown(index: u32, deps: Option<&[u32]>, kinds: Option<&[DependencyKind]>) -> Unknown {
    Unknown {
        index,
        dependencies: deps.map(<[u32]>::to_vec),
        dependencies_kind: kinds.map(<[DependencyKind]>::to_vec),
    }
}

/// 1-based index of the variable called `name`.
pub fn index_of(md: &ModelDescription, name: &str) -> u32 {
    md.model_variables
        .iter()
        .position(|v| v.name == name)
        .expect(name) as u32
        + 1
}

pub fn real_mut<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut RealVariable {
    let i = index_of(md, name) as usize - 1;
    match &mut md.model_variables[i].kind {
        VariableKind::Real(r) => r,
        _ => panic!("{name} is not Real"),
    }
}

pub fn var_mut<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut ScalarVariable {
    let i = index_of(md, name) as usize - 1;
    &mut md.model_variables[i]
}

pub fn rich() -> ModelDescription {
    use Causality::*;
    use DependencyKind as K;
    use Variability::*;

    let b = BaseUnit::default;
    let unit_definitions = vec![
        unit(
            "m",
            BaseUnit { m: 1, ..b() },
            &[("ft", 3.280839895013123, 0.0), ("km", 0.001, 0.0)],
        ),
        unit(
            "rad",
            BaseUnit { rad: 1, ..b() },
            &[("deg", 57.29577951308232, 0.0)],
        ),
        unit(
            "m/s",
            BaseUnit { m: 1, s: -1, ..b() },
            &[("kt", 1.9438444924406046, 0.0), ("km/h", 3.6, 0.0)],
        ),
        unit("m/s2", BaseUnit { m: 1, s: -2, ..b() }, &[]),
        unit("K", BaseUnit { k: 1, ..b() }, &[("degC", 1.0, -273.15)]),
        unit(
            "degF",
            BaseUnit {
                k: 1,
                factor: 0.5555555555555556,
                offset: 255.3722222222222,
                ..b()
            },
            &[],
        ),
        unit(
            "s",
            BaseUnit { s: 1, ..b() },
            &[("h", 0.0002777777777777778, 0.0)],
        ),
        unit(
            "N",
            BaseUnit {
                kg: 1,
                m: 1,
                s: -2,
                ..b()
            },
            &[],
        ),
        unit("kg", BaseUnit { kg: 1, ..b() }, &[]),
        unit(
            "all",
            BaseUnit {
                kg: 1,
                m: -3,
                s: 2,
                a: -1,
                k: 4,
                mol: 1,
                cd: 2,
                rad: -2,
                factor: 2.0,
                offset: 1.0,
            },
            &[],
        ),
        unit("1", b(), &[]),
        Unit {
            name: "W/m2".into(),
            base_unit: None,
            display_units: vec![],
        },
    ];

    let type_definitions = vec![
        SimpleType {
            name: "Angle".into(),
            description: Some("plane angle".into()),
            kind: SimpleTypeKind::Real(RealType {
                quantity: Some("Angle".into()),
                unit: Some("rad".into()),
                display_unit: Some("deg".into()),
                min: Some(-std::f64::consts::PI),
                max: Some(std::f64::consts::PI),
                ..Default::default()
            }),
        },
        SimpleType {
            name: "TemperatureDifference".into(),
            description: None,
            kind: SimpleTypeKind::Real(RealType {
                quantity: Some("ThermodynamicTemperature".into()),
                unit: Some("K".into()),
                display_unit: None,
                relative_quantity: true,
                min: Some(0.0),
                max: Some(f64::INFINITY),
                nominal: Some(300.0),
                unbounded: true,
            }),
        },
        SimpleType {
            name: "Count".into(),
            description: None,
            kind: SimpleTypeKind::Integer(IntegerType {
                quantity: Some("Count".into()),
                min: Some(0),
                max: Some(1000),
            }),
        },
        SimpleType {
            name: "Switch".into(),
            description: Some("on/off".into()),
            kind: SimpleTypeKind::Boolean,
        },
        SimpleType {
            name: "Label".into(),
            description: None,
            kind: SimpleTypeKind::String,
        },
        SimpleType {
            name: "FlightPhase".into(),
            description: Some("phase of flight".into()),
            kind: SimpleTypeKind::Enumeration(EnumerationType {
                quantity: Some("Phase".into()),
                items: vec![
                    EnumerationItem {
                        name: "taxi".into(),
                        value: 1,
                        description: None,
                    },
                    EnumerationItem {
                        name: "climb".into(),
                        value: 2,
                        description: Some("climbing".into()),
                    },
                    EnumerationItem {
                        name: "cruise".into(),
                        value: 3,
                        description: None,
                    },
                    EnumerationItem {
                        name: "descent".into(),
                        value: -4,
                        description: None,
                    },
                ],
            }),
        },
    ];

    let r = RealVariable::default;
    let mut vars = vec![
        /* 1 */
        real(
            "time",
            0,
            Independent,
            Continuous,
            RealVariable {
                unit: Some("s".into()),
                ..r()
            },
        ),
        /* 2 */
        real(
            "env.g",
            1,
            Parameter,
            Fixed,
            RealVariable {
                unit: Some("m/s2".into()),
                start: Some(9.81),
                ..r()
            },
        ),
        /* 3 */
        real(
            "env.r_earth",
            2,
            Parameter,
            Tunable,
            RealVariable {
                unit: Some("m".into()),
                min: Some(0.0),
                max: Some(f64::INFINITY),
                start: Some(6356766.0),
                ..r()
            },
        ),
        /* 4 */
        real(
            "k_small",
            3,
            Parameter,
            Fixed,
            RealVariable {
                nominal: Some(1e-300),
                start: Some(1e-300),
                ..r()
            },
        ),
        /* 5 */
        real(
            "mass0",
            4,
            CalculatedParameter,
            Fixed,
            RealVariable {
                unit: Some("kg".into()),
                ..r()
            },
        ),
        /* 6 */
        real(
            "mass_guess",
            5,
            CalculatedParameter,
            Tunable,
            RealVariable {
                start: Some(0.1),
                ..r()
            },
        ),
        /* 7 */
        real(
            "thrust[1]",
            6,
            Input,
            Continuous,
            RealVariable {
                unit: Some("N".into()),
                start: Some(0.0),
                ..r()
            },
        ),
        /* 8 */
        real(
            "thrust[2]",
            7,
            Input,
            Continuous,
            RealVariable {
                unit: Some("N".into()),
                start: Some(-0.0),
                ..r()
            },
        ),
        /* 9 */
        var(
            "gear",
            0,
            Input,
            Discrete,
            None,
            VariableKind::Boolean(BooleanVariable {
                declared_type: Some("Switch".into()),
                start: Some(false),
            }),
        ),
        /* 10 */
        var(
            "mode",
            0,
            Input,
            Discrete,
            None,
            VariableKind::Enumeration(EnumerationVariable {
                declared_type: "FlightPhase".into(),
                quantity: Some("Phase".into()),
                min: Some(-4),
                max: Some(3),
                start: Some(2),
            }),
        ),
        /* 11 */
        var(
            "count_in",
            1,
            Input,
            Discrete,
            None,
            VariableKind::Integer(IntegerVariable {
                declared_type: Some("Count".into()),
                start: Some(3),
                ..Default::default()
            }),
        ),
        /* 12 */
        real(
            "body.h",
            8,
            Output,
            Continuous,
            RealVariable {
                quantity: Some("Length".into()),
                unit: Some("m".into()),
                display_unit: Some("ft".into()),
                min: Some(-500.0),
                max: Some(30000.0),
                nominal: Some(1000.0),
                start: Some(1000.0),
                ..r()
            },
        ),
        /* 13 */
        real(
            "der(body.h)",
            9,
            Local,
            Continuous,
            RealVariable {
                unit: Some("m/s".into()),
                derivative: Some(12),
                ..r()
            },
        ),
        /* 14 */
        real(
            "body.v",
            10,
            Local,
            Continuous,
            RealVariable {
                unit: Some("m/s".into()),
                display_unit: Some("kt".into()),
                relative_quantity: Some(false),
                unbounded: Some(false),
                start: Some(100.0),
                ..r()
            },
        ),
        /* 15 */
        real(
            "der(body.v)",
            11,
            Local,
            Continuous,
            RealVariable {
                derivative: Some(14),
                unit: Some("m/s2".into()),
                ..r()
            },
        ),
        /* 16 */
        real(
            "body.gamma",
            12,
            Output,
            Continuous,
            RealVariable {
                declared_type: Some("Angle".into()),
                ..r()
            },
        ),
        /* 17 */
        var(
            "phase",
            2,
            Output,
            Discrete,
            Some(Initial::Exact),
            VariableKind::Enumeration(EnumerationVariable {
                declared_type: "FlightPhase".into(),
                start: Some(1),
                ..Default::default()
            }),
        ),
        /* 18 */
        var(
            "n_steps",
            3,
            Output,
            Discrete,
            None,
            VariableKind::Integer(IntegerVariable {
                min: Some(0),
                ..Default::default()
            }),
        ),
        /* 19 */
        var(
            "stalled",
            1,
            Output,
            Discrete,
            Some(Initial::Approx),
            VariableKind::Boolean(BooleanVariable {
                declared_type: None,
                start: Some(true),
            }),
        ),
        /* 20 */
        real(
            "pi",
            13,
            Output,
            Constant,
            RealVariable {
                start: Some(std::f64::consts::PI),
                ..r()
            },
        ),
        /* 21 */
        var(
            "version",
            0,
            Local,
            Constant,
            None,
            VariableKind::String(StringVariable {
                declared_type: Some("Label".into()),
                start: Some("1.0 <beta> & \"quoted\" 'single'".into()),
            }),
        ),
        /* 22 */
        var(
            "label",
            1,
            Local,
            Fixed,
            None,
            VariableKind::String(StringVariable::default()),
        ),
        /* 23 */
        real(
            "tunable_local",
            14,
            Local,
            Tunable,
            RealVariable {
                start: Some(0.5),
                ..r()
            },
        ),
        /* 24 */
        var(
            "disc_local",
            4,
            Local,
            Discrete,
            Some(Initial::Exact),
            VariableKind::Integer(IntegerVariable {
                min: Some(-10),
                max: Some(10),
                start: Some(-7),
                ..Default::default()
            }),
        ),
        /* 25 */
        real(
            "body.'quoted name #1'",
            15,
            Local,
            Continuous,
            RealVariable {
                start: Some(1e-7),
                ..r()
            },
        ),
        /* 26 */
        real(
            "T_total",
            16,
            Output,
            Continuous,
            RealVariable {
                declared_type: Some("TemperatureDifference".into()),
                display_unit: Some("degC".into()),
                start: Some(288.15),
                ..r()
            },
        ),
        /* 27 */
        real(
            "fixed_local",
            17,
            Local,
            Fixed,
            RealVariable {
                min: Some(f64::NEG_INFINITY),
                max: Some(1.7976931348623157e308),
                ..r()
            },
        ),
    ];
    vars[22].initial = Some(Initial::Approx); // tunable_local
    vars[24].initial = Some(Initial::Approx); // quoted name
    vars[25].initial = Some(Initial::Approx); // T_total
    vars[5].initial = Some(Initial::Approx); // mass_guess
    vars[11].initial = Some(Initial::Exact); // body.h
    vars[13].initial = Some(Initial::Approx); // body.v
    vars[1].description = Some("gravitational acceleration, as in the paper".into());
    vars[24].description = Some("line one\nline two\tand a tab; <tag> & \"quotes\"".into());

    let model_structure = ModelStructure {
        outputs: vec![
            unknown(12, Some(&[12]), Some(&[K::Constant])),
            unknown(
                16,
                Some(&[7, 8, 12, 14]),
                Some(&[K::Dependent, K::Dependent, K::Fixed, K::Tunable]),
            ),
            unknown(17, None, None),
            unknown(18, Some(&[1]), Some(&[K::Dependent])),
            unknown(19, Some(&[]), None),
            unknown(20, Some(&[]), Some(&[])),
            unknown(
                26,
                Some(&[9, 10, 11]),
                Some(&[K::Discrete, K::Discrete, K::Dependent]),
            ),
        ],
        derivatives: vec![
            unknown(13, Some(&[14]), Some(&[K::Constant])),
            unknown(15, Some(&[1, 7, 8, 12, 14]), None),
        ],
        initial_unknowns: vec![
            unknown(5, Some(&[2, 3]), Some(&[K::Dependent, K::Constant])),
            unknown(6, Some(&[]), None),
            unknown(13, Some(&[7, 8]), None),
            unknown(14, None, None),
            unknown(15, Some(&[1, 2, 7, 8, 12]), None),
            unknown(16, Some(&[12]), None),
            unknown(18, Some(&[]), None),
            unknown(19, Some(&[]), None),
            unknown(26, Some(&[9, 10, 11, 17, 24]), None),
        ],
    };

    let mut md = ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "Rich Model: every element".into(),
        guid: String::new(),
        description: Some(
            "A model using every element of FMI 2.0 <modelDescription> & more".into(),
        ),
        author: Some("model-description tests".into()),
        version: Some("1.0".into()),
        copyright: Some("© 2025 Example & Co".into()),
        license: Some("MIT OR Apache-2.0".into()),
        generation_tool: Some("model-description".into()),
        generation_date_and_time: Some("2025-01-01T00:00:00Z".into()),
        variable_naming_convention: NamingConvention::Structured,
        number_of_event_indicators: None,
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            model_identifier: "RichModel".into(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: true,
            can_interpolate_inputs: true,
            max_output_derivative_order: 1,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: false,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
            source_files: vec![],
        }),
        unit_definitions,
        type_definitions,
        log_categories: vec![
            Category {
                name: "logStatusError".into(),
                description: Some("Errors".into()),
            },
            Category {
                name: "logStatusWarning".into(),
                description: Some("Warnings".into()),
            },
            Category {
                name: "logEvents".into(),
                description: None,
            },
            Category {
                name: "logCalls".into(),
                description: Some("Call trace".into()),
            },
        ],
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(3600.0),
            tolerance: Some(1e-7),
            step_size: Some(0.01),
        }),
        model_variables: vars,
        model_structure,
    };
    md.guid = interface_guid(&md);
    md
}

/// `rich()` plus a ModelExchange element, source files and the
/// Model-Exchange-only attributes.
pub fn rich_with_model_exchange() -> ModelDescription {
    let mut md = rich();
    md.number_of_event_indicators = Some(0);
    md.model_exchange = Some(ModelExchange {
        model_identifier: "RichModel".into(),
        needs_execution_tool: true,
        completed_integrator_step_not_needed: true,
        can_be_instantiated_only_once_per_process: true,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: true,
        source_files: vec!["model.c".into(), "sub/dir/solver.c".into()],
    });
    let cs = md.co_simulation.as_mut().unwrap();
    cs.source_files = vec!["model.c".into()];
    cs.needs_execution_tool = true;
    cs.can_run_asynchronuously = true;
    cs.can_be_instantiated_only_once_per_process = true;
    cs.provides_directional_derivative = true;
    real_mut(&mut md, "body.h").reinit = true;
    var_mut(&mut md, "thrust[1]").can_handle_multiple_set_per_time_instant = Some(false);
    md.guid = interface_guid(&md);
    md
}
