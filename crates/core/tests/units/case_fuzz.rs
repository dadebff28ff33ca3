//! A fuzz of the case layer (`case/mod.rs`, `case/validate.rs`, `case/build.rs`), driven by
//! proptest: the repository's case files are the corpus, mutated by `--set` overrides of
//! their own keys with hostile values and by line-level edits of their text. Whatever comes
//! in, loading never panics, an error names a key, a line or the override, and an accepted
//! case builds or is refused the same way. PROPTEST_CASES raises the count (default 96, a few
//! seconds; CI runs the default); failures are kept in `case_fuzz.proptest-regressions` beside
//! this file. Found so far: a hydrostatic surface far above the fluid (`profile.surface=1e300`)
//! made the layered profile sample the whole height, a hang.

use proptest::prelude::*;
use sphale_core::case::{Case, CaseError};
use std::panic::{AssertUnwindSafe, catch_unwind};

const CORPUS: [(&str, &str); 10] = [
    (
        "dam_break_column",
        include_str!("../../../../cases/dam_break_column.toml"),
    ),
    (
        "dam_break_pysph",
        include_str!("../../../../cases/dam_break_pysph.toml"),
    ),
    (
        "dam_break_tank",
        include_str!("../../../../cases/dam_break_tank.toml"),
    ),
    (
        "dam_break_water_air",
        include_str!("../../../../cases/dam_break_water_air.toml"),
    ),
    (
        "hydrostatic_tank",
        include_str!("../../../../cases/hydrostatic_tank.toml"),
    ),
    (
        "lock_exchange",
        include_str!("../../../../cases/lock_exchange.toml"),
    ),
    (
        "rayleigh_taylor",
        include_str!("../../../../cases/rayleigh_taylor.toml"),
    ),
    (
        "rotating_patch",
        include_str!("../../../../cases/rotating_patch.toml"),
    ),
    (
        "shock_tube",
        include_str!("../../../../cases/shock_tube.toml"),
    ),
    (
        "taylor_green",
        include_str!("../../../../cases/taylor_green.toml"),
    ),
];

/// Values that have broken parsers before: non-numbers, signs, extremes, wrong types, and
/// paths for the name. Numbers are bounded to at most 4× the particles of the corpus case
/// (the scalings) or absurd enough to be refused, so that a build stays cheap.
const HOSTILE: [&str; 22] = [
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e-300",
    "1e300",
    "-1e12",
    "3",
    "\"\"",
    "\"x\"",
    "\"../up\"",
    "\"/abs\"",
    "true",
    "[]",
    "[1.0]",
    "[1.0, 2.0, 3.0, 4.0]",
    "{}",
    "[[1.0]]",
    "\"wendland_c2\"",
    "18446744073709551616",
    "-0.0",
];

/// Every leaf key of a case table, dotted, with list indices (`fluid.0.region.1.max`).
fn leaves(prefix: &str, value: &toml::Value, out: &mut Vec<String>) {
    match value {
        toml::Value::Table(t) => {
            for (k, v) in t {
                leaves(&join(prefix, k), v, out);
            }
        }
        toml::Value::Array(a) if a.iter().all(|v| v.is_table()) && !a.is_empty() => {
            for (i, v) in a.iter().enumerate() {
                leaves(&join(prefix, &i.to_string()), v, out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// A mutation of one corpus case.
#[derive(Clone, Debug)]
enum Mutation {
    /// `--set <leaf k>=<HOSTILE v>`.
    Hostile { leaf: usize, value: usize },
    /// `--set <leaf k>=<its number scaled by s>` (numbers only; s ∈ {0.5, 2, −1}).
    Scale { leaf: usize, factor: f64 },
    /// `--set <a key the schema does not know>=1`.
    Unknown { leaf: usize },
    /// The text with line k removed, doubled, or cut in the middle.
    Line { line: usize, edit: u8 },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0..HOSTILE.len()).prop_map(|(leaf, value)| Mutation::Hostile { leaf, value }),
        2 => (any::<usize>(), prop::sample::select(vec![0.5, 2.0, -1.0])).prop_map(|(leaf, factor)| Mutation::Scale { leaf, factor }),
        1 => any::<usize>().prop_map(|leaf| Mutation::Unknown { leaf }),
        3 => (any::<usize>(), 0u8..3).prop_map(|(line, edit)| Mutation::Line { line, edit }),
    ]
}

/// The case text and overrides a mutation gives.
fn apply(text: &str, m: &Mutation) -> (String, Vec<String>) {
    let table: toml::Value = toml::from_str(text).expect("corpus cases parse");
    let mut keys = Vec::new();
    leaves("", &table, &mut keys);
    let pick = |k: usize| &keys[k % keys.len()];
    match *m {
        Mutation::Hostile { leaf, value } => (
            text.to_string(),
            vec![format!("{}={}", pick(leaf), HOSTILE[value])],
        ),
        Mutation::Scale { leaf, factor } => {
            let key = pick(leaf);
            let value = key
                .split('.')
                .try_fold(&table, |node, part| match part.parse::<usize>() {
                    Ok(i) => node.get(i),
                    Err(_) => node.get(part),
                });
            let scaled = match value {
                Some(toml::Value::Float(x)) => format!("{}", x * factor),
                Some(toml::Value::Integer(n)) => format!("{}", (*n as f64 * factor) as i64),
                Some(toml::Value::Array(a)) => {
                    let xs: Vec<String> = a
                        .iter()
                        .map(|v| format!("{:?}", v.as_float().unwrap_or(1.0) * factor))
                        .collect();
                    format!("[{}]", xs.join(", "))
                }
                _ => "0.5".to_string(),
            };
            (text.to_string(), vec![format!("{key}={scaled}")])
        }
        Mutation::Unknown { leaf } => (text.to_string(), vec![format!("{}_typo=1", pick(leaf))]),
        Mutation::Line { line, edit } => {
            let lines: Vec<&str> = text.lines().collect();
            let k = line % lines.len();
            let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            match edit {
                0 => {
                    out.remove(k);
                }
                1 => out.insert(k, lines[k].to_string()),
                _ => {
                    let cut = lines[k].len() / 2;
                    let cut = (0..=cut)
                        .rev()
                        .find(|&c| lines[k].is_char_boundary(c))
                        .unwrap_or(0);
                    out[k] = lines[k][..cut].to_string();
                }
            }
            (out.join("\n"), Vec::new())
        }
    }
}

/// An error a user can act on: it points at a key or a line, or quotes the override.
fn actionable(e: &CaseError) -> bool {
    e.key.is_some() || e.line.is_some() || e.message.contains("override")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]
    #[test]
    fn hostile_cases_are_refused_clearly_or_run(case in 0..CORPUS.len(), m in mutation()) {
        let (name, text) = CORPUS[case];
        let (text, overrides) = apply(text, &m);
        // FUZZ_TRACE=1 prints each input first, so that a hang shows its cause.
        if std::env::var_os("FUZZ_TRACE").is_some() {
            eprintln!("fuzz: {name} {m:?} {overrides:?}");
        }
        let loaded = catch_unwind(AssertUnwindSafe(|| {
            Case::from_text(&text, "fuzz.toml", Some(name.to_string()), &overrides)
        }));
        let Ok(loaded) = loaded else {
            return Err(TestCaseError::fail(format!("loading panicked on {m:?}")));
        };
        match loaded {
            Err(e) => prop_assert!(actionable(&e), "{m:?}: {e}"),
            Ok(c) => {
                prop_assert!(c.output_times().len() as u64 <= sphale_core::case::MAX_OUTPUTS + 2);
                let built = catch_unwind(AssertUnwindSafe(|| c.build(Some(1)).map(|_| ())));
                match built {
                    Err(_) => return Err(TestCaseError::fail(format!("building panicked on {m:?}"))),
                    Ok(Err(e)) => prop_assert!(actionable(&e), "{m:?}: {e}"),
                    Ok(Ok(())) => {}
                }
            }
        }
    }
}

/// The fuzz's first find: the layered hydrostatic profile stepped from the surface down in
/// Δx/8 samples, so a surface 1e300 above the fluid never finished building.
#[test]
fn a_surface_far_above_the_fluid_is_one_layer() {
    let (name, text) = CORPUS[5];
    assert_eq!(name, "lock_exchange");
    let far = ["fluid.0.profile.surface=1e300".to_string()];
    let case = Case::from_text(text, "fuzz.toml", None, &far).unwrap();
    match case.build(Some(1)) {
        Ok(_) => {}
        Err(e) => assert!(actionable(&e), "{e}"),
    }
}
