use sphale_core::case::*;

/// The smallest valid case: a periodic box of water (also used by `output.rs`).
pub const MINIMAL: &str = r#"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = [true, true]
[resolution]
dx = 0.1
[eos]
type = "tait"
rho0 = 1000.0
c0 = 10.0
[time]
end = 0.1
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 1.0]
"#;

fn parse(text: &str, overrides: &[&str]) -> Result<Case, CaseError> {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Case::from_text(text, "test.toml", Some("t".into()), &o)
}

#[test]
fn overrides_reach_nested_and_indexed_keys() {
    let c = parse(
        MINIMAL,
        &[
            "resolution.dx=0.05",
            "fluid.0.density=1010",
            "scheme.transport=eulerian",
        ],
    )
    .unwrap();
    assert_eq!(c.spec.resolution.dx, 0.05);
    assert_eq!(c.spec.fluid[0].density, Some(1010.0));
    assert_eq!(c.spec.scheme.transport, spec::TransportKind::Eulerian);
    assert!(c.text.contains("0.05"));
}

#[test]
fn unknown_key_names_line_and_key() {
    let text = MINIMAL.replace("dx = 0.1", "dx = 0.1\nspacing = 2");
    let e = parse(&text, &[]).unwrap_err();
    assert_eq!(e.line, Some(9));
    assert_eq!(e.key.as_deref(), Some("resolution.spacing"));
    assert!(e.message.contains("unknown field `spacing`"), "{e}");
}

#[test]
fn bad_override_is_reported() {
    let e = parse(MINIMAL, &["resolution.dxx=0.05"]).unwrap_err();
    assert!(e.to_string().contains("dxx"), "{e}");
    let e = parse(MINIMAL, &["fluid.3.density=1"]).unwrap_err();
    assert!(e.message.contains("out of range"), "{e}");
    let e = parse(MINIMAL, &["resolution"]).unwrap_err();
    assert!(e.message.contains("key=value"), "{e}");
}

/// `time.cfl` is one number or one per flux; a flux left out keeps its rule's default, and an
/// entry is checked even when the case runs the other flux.
#[test]
fn cfl_is_one_number_or_one_per_flux() {
    let cfl = |o: &[&str]| parse(MINIMAL, o).unwrap().spec.cfl();
    assert_eq!(cfl(&["scheme.flux=gamma"]), 0.3);
    assert_eq!(cfl(&["scheme.flux=hllc"]), 0.6);
    assert_eq!(cfl(&["scheme.flux=hllc", "time.cfl=0.25"]), 0.25);
    let per_flux = MINIMAL.replace("end = 0.1", "end = 0.1\ncfl = { gamma = 0.5 }");
    let cfl = |flux: &str| {
        let o = [format!("scheme.flux={flux}")];
        Case::from_text(&per_flux, "test.toml", None, &o)
            .unwrap()
            .spec
            .cfl()
    };
    assert_eq!((cfl("gamma"), cfl("hllc")), (0.5, 0.6));
    let e = parse(MINIMAL, &["scheme.flux=gamma", "time.cfl={hllc=1.5}"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("time.cfl.hllc"), "{e}");
    assert!(e.message.contains("(0, 1]"), "{e}");
    let e = parse(MINIMAL, &["time.cfl={gama=0.5}"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("time.cfl"), "{e}");
    assert!(e.message.contains("keys `gamma` and `hllc`"), "{e}");
}

/// MINIMAL with two materials in place of [eos], the fluid block `block` and a region
/// over its upper half of material `region_material`.
fn two_fluids(block: &str, region_material: &str) -> String {
    let eos = "[eos]\ntype = \"tait\"\nrho0 = 1000.0\nc0 = 10.0\n";
    let head = &MINIMAL[..MINIMAL.find("[[fluid]]").expect("MINIMAL has a block")];
    head.replace(eos, "")
        + &format!(
            r#"
[[material]]
name = "a"
eos = {{ type = "tait", rho0 = 1000.0, c0 = 10.0 }}
[[material]]
name = "b"
eos = {{ type = "linear", rho0 = 1.0, c0 = 20.0 }}
{block}
[[fluid.region]]
min = [0.0, 0.5]
max = [1.0, 1.0]
material = "{region_material}"
"#
        )
}

#[test]
fn material_errors_name_the_key_and_the_fix() {
    let block = "[[fluid]]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\nmaterial = \"a\"";
    let ok = parse(&two_fluids(block, "b"), &[]).unwrap();
    assert_eq!(ok.spec.material.len(), 2);
    let e = parse(&two_fluids(block, "c"), &[]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("fluid.0.region.0.material"));
    assert!(
        e.message.contains("\"c\" is not a [[material]]") && e.message.contains("\"a\""),
        "{e}"
    );
    // A block without a material whose lower half no region covers: refused at build,
    // naming the block and the particle.
    let bare = "[[fluid]]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]";
    let case = parse(&two_fluids(bare, "b"), &[]).unwrap();
    let e = case
        .build(Some(1))
        .err()
        .expect("a particle without material");
    assert_eq!(e.key.as_deref(), Some("fluid.0"));
    assert!(e.message.contains("has no material"), "{e}");
    // [eos] beside materials, three materials, viscosity outside the materials.
    let both = two_fluids(block, "b") + "[eos]\ntype = \"linear\"\nrho0 = 1.0\nc0 = 1.0\n";
    let e = parse(&both, &[]).unwrap_err();
    assert!(
        e.key.as_deref() == Some("eos") && e.message.contains("not both"),
        "{e}"
    );
    let three = two_fluids(block, "b")
        + "[[material]]\nname = \"c\"\neos = { type = \"linear\", rho0 = 1.0, c0 = 1.0 }\n";
    let e = parse(&three, &[]).unwrap_err();
    assert!(e.message.contains("holds two"), "{e}");
    let viscous = two_fluids(block, "b") + "[viscosity]\nnu = 1e-6\n";
    let e = parse(&viscous, &[]).unwrap_err();
    assert!(
        e.key.as_deref() == Some("viscosity") && e.message.contains("nu = "),
        "{e}"
    );
    let e = parse(&two_fluids(block, "b"), &["material.1.name=a"]).unwrap_err();
    assert!(e.message.contains("names two materials"), "{e}");
    let e = parse(&two_fluids(block, "b"), &["material.1.eos.c0=-1"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("material.1.eos.c0"));
    let e = parse(MINIMAL, &["fluid.0.material=water"]).unwrap_err();
    assert!(e.message.contains("defines none"), "{e}");
}

#[test]
fn output_times_include_start_and_end() {
    let c = parse(MINIMAL, &["time.output_interval=0.03"]).unwrap();
    assert_eq!(c.output_times().len(), 5);
    let t: Vec<f64> = c.output_times().collect();
    assert_eq!(t.len(), 5);
    assert!(t[0] == 0.0 && (t[3] - 0.09).abs() < 1e-15 && t[4] == 0.1);
}

/// A schedule is generated as it is consumed: 1e33 stops cost nothing until reached (the
/// list of every time once panicked on its capacity), and it ends exactly at `end`.
#[test]
fn schedules_are_lazy_and_end_at_the_end() {
    let mut far = Schedule::new(0.0, 1e30, Some(1e-3));
    assert_eq!(far.len(), usize::MAX);
    assert_eq!(far.next(), Some(1e-3));
    assert_eq!(far.next(), Some(2e-3));
    let near: Vec<f64> = Schedule::new(1.0, 1.25, Some(0.1)).collect();
    assert_eq!(near.len(), 3);
    assert!((near[1] - 1.2).abs() < 1e-15 && near[2] == 1.25);
    // No sliver interval: an end within round-off of a multiple is that multiple.
    let exact: Vec<f64> = Schedule::new(0.0, 0.3, Some(0.1)).collect();
    assert_eq!(exact.len(), 3);
    assert_eq!(Schedule::new(0.0, 0.3, None).collect::<Vec<_>>(), [0.3]);
    assert_eq!(Schedule::new(0.3, 0.3, Some(0.1)).count(), 0);
}
