//! Case files: TOML parsed with serde (unknown keys rejected), command-line overrides
//! (`--set key=value`), validation with errors that name the file, line, key and the fix,
//! and the construction of a ready-to-run simulation.

mod build;
pub mod locate;
pub mod profiles;
pub mod spec;
mod validate;
pub mod wall_lattice;

pub use build::AnySimulation;
pub use spec::CaseSpec;
pub use validate::{MAX_OUTPUTS, MAX_PARTICLES};

use std::fmt;
use std::path::Path;

/// A case that could not be read or is not valid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct CaseError {
    /// The file (or "<string>") the case came from.
    pub file: String,
    /// 1-based line of the offending entry, where known.
    pub line: Option<usize>,
    /// Dotted key of the offending entry, where known.
    pub key: Option<String>,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        write!(f, ": ")?;
        if let Some(key) = &self.key {
            write!(f, "key `{key}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

/// A parsed and validated case.
#[derive(Clone, Debug)]
pub struct Case {
    /// The typed content.
    pub spec: CaseSpec,
    /// Where it came from (for messages).
    pub source: String,
    /// The resolved TOML text (after overrides), stored in every output file.
    pub text: String,
    /// Case name: `name` from the file, else the file stem.
    pub name: String,
    /// Particles given by the caller (e.g. numpy arrays), added to the `[[fluid]]` blocks.
    pub particles: Option<ParticleInput>,
}

/// Particles brought by the caller instead of (or besides) lattice blocks, flattened row-major
/// (`positions[i * d + a]`). Absent fields take the defaults of a `[[fluid]]` block.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParticleInput {
    /// Positions, N×d.
    pub positions: Vec<f64>,
    /// Velocities, N×d (default 0).
    pub velocity: Option<Vec<f64>>,
    /// Densities, N (default ρ0, or from `pressure`).
    pub density: Option<Vec<f64>>,
    /// Pressures, N (alternative to `density`).
    pub pressure: Option<Vec<f64>>,
    /// Volumes ω, N (default Δx^d).
    pub volume: Option<Vec<f64>>,
}

impl Case {
    /// Reads and validates a case file, applying `overrides` of the form `key=value`.
    pub fn from_file(path: &Path, overrides: &[String]) -> Result<Self, CaseError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| CaseError {
            file: source.clone(),
            line: None,
            key: None,
            message: format!("cannot read the case file: {e}"),
        })?;
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        Self::from_text(&text, &source, stem, overrides)
    }

    /// Parses and validates case text; `source` labels messages, `default_name` is used when
    /// the text has no `name`.
    pub fn from_text(
        text: &str,
        source: &str,
        default_name: Option<String>,
        overrides: &[String],
    ) -> Result<Self, CaseError> {
        let err = |line, key, message| CaseError {
            file: source.to_string(),
            line,
            key,
            message,
        };
        let table: toml::Table = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| locate::line_of(text, s.start));
            err(line, None, format!("invalid TOML: {}", e.message().trim()))
        })?;
        // Errors in the file itself come with the file's line numbers.
        if let Err(e) = toml::from_str::<CaseSpec>(text) {
            let line = e.span().map(|s| locate::line_of(text, s.start));
            let key = line.and_then(|l| locate::key_at(text, l));
            return Err(err(line, key, schema_message(e.message())));
        }
        let (spec, resolved) = if overrides.is_empty() {
            (
                toml::from_str::<CaseSpec>(text).expect("checked above"),
                text.to_string(),
            )
        } else {
            let mut table = table;
            for o in overrides {
                apply_override(&mut table, o).map_err(|m| err(None, None, m))?;
            }
            let resolved = toml::to_string(&table).map_err(|e| err(None, None, e.to_string()))?;
            let spec = toml::from_str::<CaseSpec>(&resolved).map_err(|e| {
                let key = e
                    .span()
                    .and_then(|s| locate::key_at(&resolved, locate::line_of(&resolved, s.start)));
                err(
                    None,
                    key,
                    format!(
                        "after the overrides {overrides:?}: {}",
                        schema_message(e.message())
                    ),
                )
            })?;
            (spec, resolved)
        };
        let name = spec
            .name
            .clone()
            .or(default_name)
            .unwrap_or_else(|| "case".to_string());
        let case = Self {
            spec,
            source: source.to_string(),
            text: resolved,
            name,
            particles: None,
        };
        validate::validate(&case, text, overrides)?;
        Ok(case)
    }

    /// Builds the particles and the monomorphised scheme; `threads` = None uses all cores.
    pub fn build(&self, threads: Option<usize>) -> Result<AnySimulation, CaseError> {
        build::build(self, threads)
    }

    /// Adds caller-given particles; checks shapes, values and that they lie in the domain.
    pub fn with_particles(mut self, input: ParticleInput) -> Result<Self, CaseError> {
        validate::particles(&self, &input)?;
        self.particles = Some(input);
        Ok(self)
    }

    /// Output times: 0, every `output_interval`, and the end time (generated as they are
    /// reached; their number is at most [`validate::MAX_OUTPUTS`] + 2).
    pub fn output_times(&self) -> impl ExactSizeIterator<Item = f64> + use<> {
        let t = &self.spec.time;
        let rest = Schedule::new(0.0, t.end, t.output_interval);
        OutputTimes { first: true, rest }
    }
}

/// 0 followed by a [`Schedule`].
struct OutputTimes {
    first: bool,
    rest: Schedule,
}

impl Iterator for OutputTimes {
    type Item = f64;
    fn next(&mut self) -> Option<f64> {
        if std::mem::take(&mut self.first) {
            Some(0.0)
        } else {
            self.rest.next()
        }
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.rest.len().saturating_add(self.first as usize);
        (n, Some(n))
    }
}

impl ExactSizeIterator for OutputTimes {}

/// Times after `start` at which to stop: every `every` (multiples of it counted from `start`)
/// and finally `end`, without a sliver interval before `end`. Generated one at a time, so that
/// an end far away costs nothing until it is reached.
#[derive(Clone, Debug)]
pub struct Schedule {
    start: f64,
    end: f64,
    every: f64,
    /// Multiples of `every` still to give: k = next..=last.
    next: u64,
    last: u64,
    /// Whether `end` itself is still to give.
    end_pending: bool,
}

impl Schedule {
    /// The schedule from `start` to `end`, stopping every `every` if given.
    pub fn new(start: f64, end: f64, every: Option<f64>) -> Self {
        let last = match every {
            // Saturating: 1e30 / 1e-3 stops are counted as u64::MAX, never allocated.
            Some(dt) if dt > 0.0 => ((end - start) / dt - 1e-9).floor().max(0.0) as u64,
            _ => 0,
        };
        let every = every.unwrap_or(f64::INFINITY);
        let last_multiple = start + last as f64 * every;
        let end_pending =
            end > start && (last == 0 || (end - last_multiple).abs() > 1e-12 * end.abs());
        Self {
            start,
            end,
            every,
            next: 1,
            last,
            end_pending,
        }
    }
}

impl Iterator for Schedule {
    type Item = f64;
    fn next(&mut self) -> Option<f64> {
        if self.next <= self.last {
            let t = self.start + self.next as f64 * self.every;
            self.next += 1;
            Some(t)
        } else if std::mem::take(&mut self.end_pending) {
            Some(self.end)
        } else {
            None
        }
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let multiples = if self.next <= self.last {
            (self.last - self.next).saturating_add(1)
        } else {
            0
        };
        let n = multiples.saturating_add(self.end_pending as u64);
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        (n, Some(n))
    }
}

impl ExactSizeIterator for Schedule {}

fn schema_message(raw: &str) -> String {
    // serde names the Rust type it expected ("expected struct ResolutionSpec"); a case file
    // has tables.
    let mut text = raw.trim().to_string();
    while let Some(at) = text.find("struct ") {
        let name_end = text[at + 7..]
            .find(|c: char| !c.is_alphanumeric())
            .map_or(text.len(), |e| at + 7 + e);
        text.replace_range(at..name_end, "a table");
    }
    let raw = text.as_str();
    if raw.starts_with("unknown field") {
        format!("{raw}; remove the key or fix its spelling")
    } else if raw.starts_with("missing field") {
        format!("{raw}; add it to the case file")
    } else {
        raw.to_string()
    }
}

/// Sets `key=value` in the parsed table. Dotted keys walk tables; integer segments index
/// arrays of tables (`fluid.0.density=1100`). The value is parsed as TOML, else taken as a
/// string (`--set scheme.transport=eulerian`).
fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), String> {
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| format!("override `{assignment}` is not of the form key=value"))?;
    let (key, raw) = (key.trim(), raw.trim());
    let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!(
            "override `{assignment}`: `{key}` is not a dotted key"
        ));
    }
    let mut root = toml::Value::Table(std::mem::take(table));
    let result =
        set_path(&mut root, &parts, 0, value).map_err(|m| format!("override `{assignment}`: {m}"));
    if let toml::Value::Table(t) = root {
        *table = t;
    }
    result
}

fn set_path(
    node: &mut toml::Value,
    parts: &[&str],
    depth: usize,
    value: toml::Value,
) -> Result<(), String> {
    let here = parts[..depth].join(".");
    let head = parts[depth];
    let last = depth + 1 == parts.len();
    let child = match node {
        toml::Value::Table(t) => {
            if last {
                t.insert(head.to_string(), value);
                return Ok(());
            }
            t.entry(head.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        }
        toml::Value::Array(items) => {
            let index: usize = head
                .parse()
                .map_err(|_| format!("`{here}` is a list; index it, e.g. `{here}.0.…`"))?;
            let len = items.len();
            let item = items.get_mut(index).ok_or_else(|| {
                format!("`{here}` has {len} entries, index {index} is out of range")
            })?;
            if last {
                *item = value;
                return Ok(());
            }
            item
        }
        _ => return Err(format!("`{here}` is a value, not a table")),
    };
    set_path(child, parts, depth + 1, value)
}
