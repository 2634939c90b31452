//! Every validation error names the file, the item and the field at fault.

mod common;

use common::{model, model_error};
use driveline::model::Model;

const HEAD: &str = "format = \"driveline-model/1\"\nname = \"bad\"\n";

fn two_nodes(extra: &str) -> String {
    format!(
        "{HEAD}[[node]]\nname = \"a\"\ninertia = 0.1\n[[node]]\nname = \"b\"\ninertia = 0.2\n{extra}"
    )
}

const SPRING: &str =
    "[[element]]\ntype = \"spring\"\nname = \"k\"\nnodes = [\"a\", \"b\"]\nstiffness = 100.0\n";

#[track_caller]
fn expect(toml: &str, parts: &[&str]) {
    let msg = model_error(toml);
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} lacks {p:?}");
    }
}

#[test]
fn a_correct_model_is_accepted_in_toml_and_json() {
    let m = model(&two_nodes(SPRING));
    assert_eq!(m.nodes.len(), 2);
    let json = r#"{"format": "driveline-model/1", "name": "bad",
        "node": [{"name": "a", "inertia": 0.1}, {"name": "b", "inertia": 0.2}],
        "element": [{"type": "spring", "name": "k", "nodes": ["a", "b"], "stiffness": 100.0}]}"#;
    assert_eq!(
        Model::from_json_str(json, "m.json").unwrap(),
        Model {
            file: "m.json".into(),
            ..m
        }
    );
}

#[test]
fn wrong_format_string() {
    expect(
        &two_nodes(SPRING).replace("driveline-model/1", "driveline-model/9"),
        &["bad.toml", "'format'", "driveline-model/9"],
    );
}

#[test]
fn unknown_field_is_a_typo() {
    expect(
        &two_nodes(&SPRING.replace("stiffness", "stifness")),
        &["bad.toml", "element 'k'", "stifness"],
    );
    expect(
        &two_nodes(SPRING).replace("inertia = 0.1", "inertia = 0.1\ninerta = 2.0"),
        &["node 'a'", "inerta"],
    );
    expect(
        &format!("{}\nsolver = 3\n", two_nodes(SPRING)).replacen(
            "name = \"bad\"",
            "name = \"bad\"\nsolvr = 1",
            1,
        ),
        &["bad.toml", "solvr"],
    );
}

#[test]
fn unknown_element_type() {
    expect(
        &two_nodes(&SPRING.replace("\"spring\"", "\"sprung\"")),
        &["element 'k'", "sprung"],
    );
}

#[test]
fn duplicate_names() {
    expect(
        &two_nodes(SPRING).replace("name = \"b\"", "name = \"a\""),
        &["node 'a'", "'name'", "duplicate"],
    );
    expect(
        &two_nodes(&format!("{SPRING}{SPRING}")),
        &["element 'k'", "'name'", "duplicate"],
    );
}

#[test]
fn bad_name_syntax() {
    expect(
        &two_nodes(&SPRING.replace("name = \"k\"", "name = \"Clutch 1\"")),
        &["element 'Clutch 1'", "'name'", "[a-z]"],
    );
}

#[test]
fn unknown_node_reference() {
    expect(
        &two_nodes(&SPRING.replace("[\"a\", \"b\"]", "[\"a\", \"c\"]")),
        &["element 'k'", "'nodes'", "unknown node 'c'"],
    );
}

#[test]
fn node_used_by_no_element() {
    let text = two_nodes(SPRING) + "[[node]]\nname = \"idle_gear\"\ninertia = 0.001\n";
    expect(&text, &["node 'idle_gear'", "used by no element"]);
}

#[test]
fn negative_inertia_mass_and_stiffness() {
    expect(
        &two_nodes(SPRING).replace("inertia = 0.2", "inertia = -0.2"),
        &["node 'b'", "'inertia'", "negative"],
    );
    expect(
        &two_nodes(&SPRING.replace("100.0", "-100.0")),
        &["element 'k'", "'stiffness'", "negative"],
    );
    let body = "[[node]]\nname = \"car\"\nkind = \"translation\"\nmass = -1200.0\n[[element]]\ntype = \"translational_spring\"\nname = \"mount\"\nnodes = [\"car\"]\nstiffness = 1e5\n";
    expect(
        &format!("{HEAD}{body}"),
        &["node 'car'", "'mass'", "negative"],
    );
}

#[test]
fn degree_of_freedom_without_mass() {
    let text = two_nodes(SPRING).replace("inertia = 0.2", "inertia = 0.0");
    expect(&text, &["bad.toml", "node 'b'", "no mass"]);
    // A massless node tied rigidly to one with mass, or given mass by a shaft, is fine.
    model(
        &two_nodes(&SPRING.replace("stiffness = 100.0\n", ""))
            .replace("inertia = 0.2", "inertia = 0.0"),
    );
    let shaft = "[[element]]\ntype = \"shaft\"\nname = \"s\"\nnodes = [\"a\", \"b\"]\nstiffness = 1e4\ninertia = 0.01\n";
    let m = model(&two_nodes(shaft).replace("inertia = 0.2", "inertia = 0.0"));
    driveline::assembly::Assembly::new(&m).unwrap();
}

#[test]
fn clutch_stages_must_increase() {
    let clutch = "[[element]]\ntype = \"clutch_damper\"\nname = \"clutch\"\nnodes = [\"a\", \"b\"]\ndrive = [{ until = 0.05, stiffness = 30.0 }, { until = 0.04, stiffness = 400.0 }]\ncoast = [{ until = 0.04, stiffness = 30.0 }]\n";
    expect(
        &two_nodes(clutch),
        &["element 'clutch'", "drive[2].until", "increase"],
    );
    let no_coast = clutch
        .replace("coast = [{ until = 0.04, stiffness = 30.0 }]", "coast = []")
        .replace("0.04, stiffness = 400", "0.3, stiffness = 400");
    expect(
        &two_nodes(&no_coast),
        &["element 'clutch'", "'coast'", "at least one stage"],
    );
}

#[test]
fn tyre_hub_must_be_a_translation_node() {
    let tyre = "[[element]]\ntype = \"tyre\"\nname = \"tyre_left\"\nwheel = \"a\"\nhub = \"b\"\nradius = 0.3\nstiffness = 2e5\n";
    expect(
        &two_nodes(&format!("{SPRING}{tyre}")),
        &[
            "element 'tyre_left'",
            "'hub'",
            "rotation node",
            "translation node",
        ],
    );
}

#[test]
fn shaft_needs_values_or_geometry_not_both() {
    let shaft =
        "[[element]]\ntype = \"shaft\"\nname = \"s\"\nnodes = [\"a\", \"b\"]\nstiffness = 1e4\n";
    expect(&two_nodes(shaft), &["element 's'", "'inertia'", "missing"]);
    let both = format!("{shaft}length = 0.5\n");
    expect(&two_nodes(&both), &["element 's'", "not both"]);
    let geometry = "[[element]]\ntype = \"shaft\"\nname = \"s\"\nnodes = [\"a\", \"b\"]\nlength = 0.6\ndiameter = 0.025\nshear_modulus = 8.0e10\ndensity = 7850.0\n";
    let m = model(&two_nodes(geometry));
    let driveline::model::Element::Shaft(s) = &m.elements[0] else {
        unreachable!()
    };
    let ip = std::f64::consts::PI * 0.025f64.powi(4) / 32.0;
    let (k, i) = s.stiffness_and_inertia();
    assert!((k - 8.0e10 * ip / 0.6).abs() < 1e-9 * k);
    assert!((i - 7850.0 * ip * 0.6).abs() < 1e-15);
}

#[test]
fn backlash_needs_a_contact_stiffness_and_input_must_exist() {
    let mesh = "[[element]]\ntype = \"gear_mesh\"\nname = \"gear3\"\nnodes = [\"a\", \"b\"]\nradii = [0.03, 0.04]\nbacklash = 1e-4\n";
    expect(
        &two_nodes(mesh),
        &["element 'gear3'", "'backlash'", "stiffness"],
    );
    let text = two_nodes(SPRING).replacen("name = \"bad\"", "name = \"bad\"\ninput = \"crank\"", 1);
    expect(&text, &["model 'bad'", "'input'", "unknown node 'crank'"]);
}

#[test]
fn clashing_rigid_ratios_are_a_lock() {
    let body = "[[node]]\nname = \"c\"\ninertia = 0.1\n[[element]]\ntype = \"gear_mesh\"\nname = \"g1\"\nnodes = [\"a\", \"b\"]\nradii = [0.02, 0.04]\n[[element]]\ntype = \"gear_mesh\"\nname = \"g2\"\nnodes = [\"b\", \"c\"]\nradii = [0.02, 0.02]\n[[element]]\ntype = \"gear_mesh\"\nname = \"g3\"\nnodes = [\"c\", \"a\"]\nradii = [0.02, 0.03]\n";
    expect(&two_nodes(body), &["element 'g3'", "lock"]);
}

#[test]
fn configuration_errors_name_the_element() {
    use driveline::laws::Configuration;
    let m = model(&two_nodes(SPRING));
    let asm = driveline::assembly::Assembly::new(&m).unwrap();
    let e = Configuration::parse(&asm, "k=open")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("'k'") && e.contains("not a clutch_damper"),
        "{e}"
    );
    let e = Configuration::parse(&asm, "nonsense")
        .unwrap_err()
        .to_string();
    assert!(e.contains("ELEMENT=STATE"), "{e}");
}

#[test]
fn values_beyond_the_overflow_bound_are_refused_by_field() {
    let mesh = "[[element]]\ntype = \"gear_mesh\"\nname = \"gear3\"\nnodes = [\"a\", \"b\"]\nradii = [0.03, 0.04]\nstiffness = 3e8\nbacklash = 1e308\n";
    expect(
        &two_nodes(mesh),
        &[
            "bad.toml",
            "element 'gear3'",
            "'backlash'",
            "1e308",
            "at most 1e150",
        ],
    );
    expect(
        &two_nodes(SPRING).replace("inertia = 0.2", "inertia = 1e300"),
        &["node 'b'", "'inertia'", "at most 1e150"],
    );
    let clutch = "[[element]]\ntype = \"clutch_damper\"\nname = \"clutch\"\nnodes = [\"a\", \"b\"]\ndrive = [{ until = 0.05, stiffness = 30.0, hysteresis = 1e308 }]\ncoast = [{ until = 0.04, stiffness = 30.0 }]\npreload_drive = 1e308\n";
    expect(
        &two_nodes(clutch),
        &["element 'clutch'", "'drive[1].hysteresis'", "at most 1e150"],
    );
    expect(
        &two_nodes(&clutch.replace("hysteresis = 1e308", "hysteresis = 1.0")),
        &["element 'clutch'", "'preload_drive'", "at most 1e150"],
    );
    let drag = format!(
        "{SPRING}[[element]]\ntype = \"drag\"\nname = \"d\"\nnodes = [\"b\"]\nconstant = 1e308\n"
    );
    expect(
        &two_nodes(&drag),
        &["element 'd'", "'constant'", "at most 1e150"],
    );
    // The bound holds for values a shaft derives from its geometry too.
    let shaft = "[[element]]\ntype = \"shaft\"\nname = \"s\"\nnodes = [\"a\", \"b\"]\nlength = 1e-100\ndiameter = 1e100\nshear_modulus = 8.0e10\ndensity = 7850.0\n";
    expect(
        &two_nodes(shaft),
        &["element 's'", "'diameter'", "stiffness G·Ip/L"],
    );
}

#[test]
fn a_road_load_beyond_the_bound_is_refused() {
    let body = "[[node]]\nname = \"car\"\nkind = \"translation\"\nmass = 1200.0\n[[element]]\ntype = \"translational_spring\"\nname = \"mount\"\nnodes = [\"car\"]\nstiffness = 1e5\n[[load]]\ntype = \"road_load\"\nnode = \"car\"\naero = 1e308\n";
    expect(
        &format!("{HEAD}{body}"),
        &["load 'car'", "'aero'", "at most 1e150"],
    );
}

#[test]
fn a_zero_stiffness_without_damping_couples_nothing() {
    expect(
        &two_nodes(&SPRING.replace("100.0", "0.0")),
        &["element 'k'", "'stiffness'", "couples nothing"],
    );
    // With damping it is a pure damper.
    model(&two_nodes(&SPRING.replace("100.0", "0.0\ndamping = 1.0")));
    let mesh = "[[element]]\ntype = \"gear_mesh\"\nname = \"gear3\"\nnodes = [\"a\", \"b\"]\nradii = [0.03, 0.04]\nstiffness = 0.0\n";
    expect(
        &two_nodes(mesh),
        &["element 'gear3'", "'stiffness'", "positive"],
    );
}

#[test]
fn the_size_of_a_model_is_bounded_before_anything_is_built() {
    let shaft = |segments: &str| {
        two_nodes(&format!(
            "[[element]]\ntype = \"shaft\"\nname = \"s\"\nnodes = [\"a\", \"b\"]\nstiffness = 1e4\ninertia = 0.01\nsegments = {segments}\n"
        ))
    };
    let start = std::time::Instant::now();
    for segments in ["1000000", "9223372036854775807"] {
        expect(
            &shaft(segments),
            &[
                "bad.toml",
                "element 's'",
                "'segments'",
                segments,
                "at most 1000000",
            ],
        );
    }
    assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());
    // The transient refuses a model too large for its dense work space, naming the shaft.
    let m = model(&shaft("9000"));
    let e = driveline::transient::Simulator::new(&m, Default::default())
        .unwrap_err()
        .to_string();
    for part in [
        "element 's'",
        "'segments'",
        "9001 coordinates",
        "at most 8000",
    ] {
        assert!(e.contains(part), "{e:?} lacks {part:?}");
    }
}

#[test]
fn a_translation_node_without_mass_is_blamed_on_its_mass() {
    let body = "[[node]]\nname = \"car\"\nkind = \"translation\"\nmass = 0.0\n[[element]]\ntype = \"translational_spring\"\nname = \"mount\"\nnodes = [\"car\"]\nstiffness = 1e5\n";
    let text = two_nodes(&format!("{SPRING}{body}"));
    expect(&text, &["node 'car'", "field 'mass'", "no mass"]);
}

#[test]
fn type_errors_name_the_key() {
    expect(
        &two_nodes(SPRING).replace("name = \"bad\"", "name = [\"bad\"]"),
        &["bad.toml", "field 'name'", "invalid type: sequence"],
    );
    // An item without a name is named by its position, and the field at fault is named.
    expect(
        &two_nodes(SPRING).replace("name = \"a\"\ninertia = 0.1", "inertia = \"heavy\""),
        &["node '#1'", "field 'inertia'", "invalid type: string"],
    );
    expect(
        &two_nodes(&SPRING.replace("stiffness = 100.0", "stiffness = [100.0]")),
        &["element 'k'", "field 'stiffness'", "invalid type: sequence"],
    );
    expect(
        &two_nodes(&SPRING.replace("\"spring\"", "3")),
        &["element 'k'", "field 'type'"],
    );
}

#[test]
fn file_errors_are_one_line_and_say_each_thing_once() {
    let msg = model_error(&format!("{HEAD}[[node]\nname = \"a\"\n"));
    assert_eq!(
        msg, "bad.toml: line 3, column 8: unclosed array table, expected `]`",
        "{msg}"
    );
    let dir = std::env::temp_dir().join(format!("driveline-validation-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("latin1.toml");
    std::fs::write(&path, b"name = \"\xe9\"\n").unwrap();
    let e = Model::from_path(&path).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains(
            "latin1.toml: cannot read the model file: stream did not contain valid UTF-8"
        ),
        "{text}"
    );
    // No chain of causes to repeat it.
    assert!(std::error::Error::source(&e).is_none());
    std::fs::remove_dir_all(&dir).unwrap();
}
