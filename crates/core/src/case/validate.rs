//! Semantic checks of a parsed case: every error names the key, the line and the fix.

use super::spec::{
    CaseSpec, EosSpec, FluidSpec, GammaVariantKind, ProfileSpec, SurfaceSpec, WallModel, WallSpec,
};
use super::wall_lattice;
use super::{Case, CaseError, locate};
use crate::particles::neighbours::MIN_PERIODIC_CELLS;

/// Most particles a case may create (indices are 32-bit).
pub const MAX_PARTICLES: usize = u32::MAX as usize / 2;

/// Most outputs a case may ask for (`time.end / time.output_interval`): each is a full copy of
/// the particles in the file, and more than this is a mistake in the interval, not a plan.
pub const MAX_OUTPUTS: u64 = 100_000;

/// What a fluid particle costs while running, its share of the walls included, by dimension.
/// 2D: 2.2 kB measured at 1 M particles (neighbour rows, pair slots, fields, states). 3D: 7.2 kB
/// at the start of the SPHERIC dam break at 1 M particles (0.68 M fluid, 80 neighbours each,
/// docs/performance.md), and the walls' rows grow as the water wets them (×1.7 over its first
/// 2 s at 83 k particles, where walls are 61 % of the particles): 9 kB. Used only to refuse a
/// case that cannot fit in the machine's memory.
const BYTES_PER_PARTICLE: [f64; 2] = [2.3e3, 9.0e3];

struct Checker<'a> {
    case: &'a Case,
    original: &'a str,
    overrides: &'a [String],
}

impl Checker<'_> {
    fn fail(&self, key: &str, message: String) -> CaseError {
        let overridden = self
            .overrides
            .iter()
            .any(|o| o.split('=').next().is_some_and(|k| k.trim() == key));
        let (line, message) = if overridden {
            (None, format!("{message} (value set by --set)"))
        } else {
            (locate::line_of_key(self.original, key), message)
        };
        CaseError {
            file: self.case.source.clone(),
            line,
            key: Some(key.to_string()),
            message,
        }
    }

    fn vector(&self, key: &str, v: &[f64]) -> Result<(), CaseError> {
        let d = self.case.spec.dimension;
        if v.len() != d {
            return Err(self.fail(
                key,
                format!(
                    "has {} components but the case is {d}-dimensional; give {d}",
                    v.len()
                ),
            ));
        }
        if let Some(bad) = v.iter().find(|c| !c.is_finite()) {
            return Err(self.fail(key, format!("component {bad} is not a finite number")));
        }
        Ok(())
    }

    fn positive(&self, key: &str, value: f64, what: &str) -> Result<(), CaseError> {
        if value > 0.0 && value.is_finite() {
            Ok(())
        } else {
            Err(self.fail(key, format!("= {value}: {what} must be a positive number")))
        }
    }

    fn within(&self, key: &str, value: f64, lo: f64, hi: f64, what: &str) -> Result<(), CaseError> {
        if value >= lo && value <= hi {
            Ok(())
        } else {
            Err(self.fail(key, format!("= {value}: {what} must lie in [{lo}, {hi}]")))
        }
    }
}

/// Checks `case`; `original` is the file text (for line numbers), `overrides` the --set list.
pub fn validate(case: &Case, original: &str, overrides: &[String]) -> Result<(), CaseError> {
    let c = Checker {
        case,
        original,
        overrides,
    };
    let s = &case.spec;
    if s.dimension != 2 && s.dimension != 3 {
        return Err(c.fail(
            "dimension",
            format!("= {}: sphale runs 2D and 3D cases; set 2 or 3", s.dimension),
        ));
    }
    let d = s.dimension;
    c.vector("domain.min", &s.domain.min)?;
    c.vector("domain.max", &s.domain.max)?;
    if let Some(p) = &s.domain.periodic
        && p.len() != d
    {
        return Err(c.fail(
            "domain.periodic",
            format!(
                "has {} entries; give one true/false per axis ({d})",
                p.len()
            ),
        ));
    }
    for a in 0..d {
        if s.domain.max[a] <= s.domain.min[a] {
            return Err(c.fail(
                "domain.max",
                format!(
                    "the domain is empty along axis {a} (max {} ≤ min {}); make domain.max larger than domain.min",
                    s.domain.max[a], s.domain.min[a]
                ),
            ));
        }
    }
    c.positive("resolution.dx", s.resolution.dx, "the particle spacing")?;
    c.within(
        "resolution.h_over_dx",
        s.resolution.h_over_dx,
        0.8,
        4.0,
        "h/Δx",
    )?;
    let support = 2.0 * s.resolution.h_over_dx * s.resolution.dx;
    if let Some(p) = &s.domain.periodic {
        for a in (0..d).filter(|&a| p[a]) {
            let l = s.domain.max[a] - s.domain.min[a];
            if l < MIN_PERIODIC_CELLS as f64 * support {
                return Err(c.fail(
                    "domain.max",
                    format!(
                        "periodic axis {a} is {l} long, shorter than {MIN_PERIODIC_CELLS} kernel supports ({}); widen it or refine resolution.dx",
                        MIN_PERIODIC_CELLS as f64 * support
                    ),
                ));
            }
        }
    }
    check_materials(&c)?;
    let sc = &s.scheme;
    c.within(
        "scheme.renormalisation_clamp",
        sc.renormalisation_clamp,
        0.0,
        1.0,
        "the clamp λ_c",
    )?;
    c.within(
        "scheme.surface_lambda",
        sc.surface_lambda,
        0.0,
        1.0,
        "the free-surface threshold",
    )?;
    c.within("scheme.xsph_epsilon", sc.xsph_epsilon, 0.0, 1.0, "XSPH ε")?;
    check_name(&c)?;
    c.positive("time.end", s.time.end, "the end time")?;
    if let Some(dt) = s.time.output_interval {
        c.positive("time.output_interval", dt, "the output interval")?;
        let outputs = (s.time.end / dt).ceil();
        if outputs > MAX_OUTPUTS as f64 {
            return Err(c.fail(
                "time.output_interval",
                format!(
                    "= {dt} gives {outputs:.3e} outputs to time.end = {}; at most {MAX_OUTPUTS} are allowed, make the interval at least {:.3e}",
                    s.time.end,
                    s.time.end / MAX_OUTPUTS as f64
                ),
            ));
        }
    }
    if let Some(dt) = s.time.max_dt {
        c.positive("time.max_dt", dt, "the time-step cap")?;
    }
    // Both fluxes' entries, also the one this run does not use (a `--set scheme.flux` away).
    for (key, cfl) in s.time.cfl.map(|c| c.entries()).unwrap_or_default() {
        if !(cfl > 0.0 && cfl <= 1.0) {
            return Err(c.fail(
                key,
                format!("= {cfl}: the Courant number must lie in (0, 1]"),
            ));
        }
    }
    c.within("scheme.gamma", sc.gamma, 0.0, 100.0, "γ")?;
    c.within("scheme.shift_r", sc.shift_r, 0.0, 10.0, "the shifting R")?;
    c.within(
        "scheme.shift_clamp",
        sc.shift_clamp,
        0.0,
        1.0,
        "the shifting clamp",
    )?;
    if let Some([lo, hi]) = sc.shift_lambda
        && !(0.0 <= lo && lo <= hi && hi <= 1.0)
    {
        return Err(c.fail(
            "scheme.shift_lambda",
            format!("= [{lo}, {hi}]: need 0 ≤ λ_low ≤ λ_high ≤ 1"),
        ));
    }
    c.within("scheme.alpha", sc.alpha, 0.0, 100.0, "α")?;
    // Like γ and α, β belongs to the γ flux; MUSCL-HLLC ignores it, so that one case file
    // runs with either flux (`--set scheme.flux=hllc`).
    c.within("scheme.beta", sc.beta, 0.0, 1000.0, "β")?;
    if let Some(tau) = sc.volume_relaxation {
        c.positive(
            "scheme.volume_relaxation",
            tau,
            "the volume relaxation time (s)",
        )?;
        if !fills_its_container(s) {
            return Err(c.fail(
                "scheme.volume_relaxation",
                format!(
                    "= {tau}: the relaxation is for fluid that fills a closed tank (no open side) or a periodic box, which the [[fluid]] boxes here do not; next to a free surface the kernel sum is below one by truncation and the surface particles would expand. Remove the key"
                ),
            ));
        }
    }
    if let Some(m) = &s.monitor {
        c.positive("monitor.every", m.every, "the monitor interval")?;
        for (k, point) in m.pressure.iter().enumerate() {
            c.vector(&format!("monitor.pressure.{k}"), point)?;
        }
        for (k, point) in m.wall_pressure.iter().enumerate() {
            c.vector(&format!("monitor.wall_pressure.{k}"), point)?;
        }
        if !m.wall_pressure.is_empty() && s.wall.is_empty() {
            return Err(c.fail(
                "monitor.wall_pressure",
                "the case has no walls to sense; add a [[wall]] or use monitor.pressure (points in the fluid)".into(),
            ));
        }
        if let Some(r) = m.sensor_radius {
            c.positive("monitor.sensor_radius", r, "the sensor window radius (m)")?;
        }
        if let Some(front) = m.front
            && front.axis() >= s.dimension
        {
            let axes = ["\"x\"", "\"y\"", "\"z\""][..s.dimension].join(", ");
            return Err(c.fail(
                "monitor.front",
                format!(
                    "= \"{}\": the case has {} axes; use one of {axes} (or \"-x\", … for the front moving towards smaller coordinates)",
                    front.name(),
                    s.dimension
                ),
            ));
        }
        for (k, point) in m.height.iter().enumerate() {
            if point.len() + 1 != s.dimension || !point.iter().all(|x| x.is_finite()) {
                return Err(c.fail(
                    &format!("monitor.height.{k}"),
                    format!(
                        "a height probe gives the {} horizontal coordinate(s) of a vertical line (the last axis is vertical)",
                        s.dimension - 1
                    ),
                ));
            }
        }
    }
    if let Some(g) = &s.gravity {
        c.vector("gravity.g", &g.g)?;
    }
    if let Some(v) = &s.viscosity {
        c.positive(
            "viscosity.nu",
            v.nu,
            "the kinematic viscosity (m²/s; water 1e-6)",
        )?;
    }
    let mut total = 0usize;
    for (b, f) in s.fluid.iter().enumerate() {
        total = total.saturating_add(check_block(&c, b, f)?);
    }
    for (w, wall) in s.wall.iter().enumerate() {
        check_wall(&c, w, wall)?;
    }
    check_mirror_angles(&c)?;
    check_overlaps(&c)?;
    if total > MAX_PARTICLES {
        return Err(c.fail("resolution.dx", format!("the case would create {total} particles, more than {MAX_PARTICLES}; coarsen resolution.dx")));
    }
    if let Some(memory) = machine_memory() {
        let need = total as f64 * BYTES_PER_PARTICLE[s.dimension - 2];
        if need > memory {
            return Err(c.fail(
                "resolution.dx",
                format!(
                    "the case would create {total} fluid particles, about {:.1} GB at {:.1} kB a particle, more than this machine's {:.1} GB; coarsen resolution.dx",
                    need / 1e9,
                    BYTES_PER_PARTICLE[s.dimension - 2] / 1e3,
                    memory / 1e9
                ),
            ));
        }
    }
    Ok(())
}

/// The machine's physical memory in bytes (Linux `/proc/meminfo`; None elsewhere).
fn machine_memory() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// The case name becomes the output file's name inside `--out`: it must be a plain file name,
/// so that nothing is written outside that folder.
fn check_name(c: &Checker<'_>) -> Result<(), CaseError> {
    let name = &c.case.name;
    let fix = "use letters, digits, '-', '_' and '.', not starting with '.'";
    let bad = if name.is_empty() {
        Some("is empty".to_string())
    } else if name.starts_with('.') {
        Some("starts with '.' (a hidden file, or a path up)".to_string())
    } else if name.len() > 200 {
        Some(format!("is {} characters long (at most 200)", name.len()))
    } else {
        name.chars()
            .find(|ch| !(ch.is_alphanumeric() || matches!(ch, '-' | '_' | '.')))
            .map(|ch| format!("contains {ch:?}, which a plain file name may not"))
    };
    match bad {
        Some(why) => Err(c.fail("name", format!("= {name:?} {why}; {fix}"))),
        None => Ok(()),
    }
}

/// Fluid blocks may touch but not overlap (particles filled twice in the same place would
/// double the mass there), and no fluid may lie inside a solid block or in the wall layers of
/// a tank's closed sides (it would start inside the wall and be blown out of it).
fn check_overlaps(c: &Checker<'_>) -> Result<(), CaseError> {
    let s = &c.case.spec;
    let half = 0.5 * s.resolution.dx;
    let d = s.dimension;
    // By how much [min, max] boxes overlap along every axis (negative: apart along one).
    let overlap = |a_min: &[f64], a_max: &[f64], b_min: &[f64], b_max: &[f64]| {
        (0..d)
            .map(|k| a_max[k].min(b_max[k]) - a_min[k].max(b_min[k]))
            .fold(f64::INFINITY, f64::min)
    };
    for (b, f) in s.fluid.iter().enumerate() {
        for (a, g) in s.fluid.iter().enumerate().take(b) {
            if overlap(&f.min, &f.max, &g.min, &g.max) > half {
                return Err(c.fail(
                    &format!("fluid.{b}.min"),
                    format!(
                        "fluid block {b} overlaps fluid block {a} (their particles would be filled twice); make them touch without overlapping, or use one block with [[fluid.region]] tables"
                    ),
                ));
            }
        }
        for (w, wall) in s.wall.iter().enumerate() {
            match wall {
                WallSpec::Block { min, max, .. } if overlap(&f.min, &f.max, min, max) > half => {
                    return Err(c.fail(
                        &format!("wall.{w}.min"),
                        format!(
                            "the solid block wall.{w} overlaps fluid block {b}; fluid would start inside the solid — shrink one of them"
                        ),
                    ));
                }
                WallSpec::Tank { min, max, open, .. }
                    if overlap(&f.min, &f.max, min, max) > half =>
                {
                    for k in 0..d {
                        let low_closed = !open.iter().any(|side| side.axis() == (k, false));
                        let high_closed = !open.iter().any(|side| side.axis() == (k, true));
                        if (low_closed && f.min[k] < min[k] - half)
                            || (high_closed && f.max[k] > max[k] + half)
                        {
                            return Err(c.fail(
                                &format!("fluid.{b}.max"),
                                format!(
                                    "fluid block {b} reaches through the closed sides of the tank wall.{w} along axis {k} (tank inside [{}, {}], block [{}, {}]); keep the fluid inside the tank",
                                    min[k], max[k], f.min[k], f.max[k]
                                ),
                            ));
                        }
                    }
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// Checks one equation of state; `prefix` is its key ("eos." or "material.k.eos.").
fn check_eos(c: &Checker<'_>, prefix: &str, eos: &EosSpec) -> Result<(), CaseError> {
    let key = |k: &str| format!("{prefix}{k}");
    match *eos {
        EosSpec::Tait {
            rho0,
            c0,
            gamma,
            background_pressure,
        } => {
            c.positive(&key("rho0"), rho0, "the reference density")?;
            c.positive(&key("c0"), c0, "the sound speed")?;
            check_offset(
                c,
                &key("background_pressure"),
                background_pressure,
                rho0,
                c0,
            )?;
            if gamma <= 1.0 || !gamma.is_finite() {
                return Err(c.fail(
                    &key("gamma"),
                    format!("= {gamma}: the Tait exponent must exceed 1 (7 for water)"),
                ));
            }
        }
        EosSpec::Linear { rho0, c0, p0 } => {
            c.positive(&key("rho0"), rho0, "the reference density")?;
            c.positive(&key("c0"), c0, "the sound speed")?;
            check_offset(c, &key("p0"), p0, rho0, c0)?;
        }
        EosSpec::IdealGas { rho0, p0, gamma } => {
            c.positive(&key("rho0"), rho0, "the reference density")?;
            c.positive(&key("p0"), p0, "the reference pressure")?;
            if gamma <= 1.0 || !gamma.is_finite() {
                return Err(c.fail(
                    &key("gamma"),
                    format!("= {gamma}: the heat-capacity ratio must exceed 1 (1.4 for air)"),
                ));
            }
        }
    }
    Ok(())
}

/// A pressure added to a barotropic law: finite, and within ±ρ0c0² (beyond that it is no
/// longer an offset but a different fluid, and the scheme's pressure scales lose their meaning).
fn check_offset(
    c: &Checker<'_>,
    key: &str,
    value: f64,
    rho0: f64,
    c0: f64,
) -> Result<(), CaseError> {
    let scale = rho0 * c0 * c0;
    if value.is_finite() && value.abs() <= scale {
        Ok(())
    } else {
        Err(c.fail(
            key,
            format!(
                "= {value}: the pressure offset must be a finite number within ±ρ0c0² = ±{scale:e} Pa (0 for a free surface)"
            ),
        ))
    }
}

/// Checks `[eos]` or the `[[material]]` tables (one of them, at most two materials, unique
/// names, their laws and viscosities) and the material names blocks and regions give.
fn check_materials(c: &Checker<'_>) -> Result<(), CaseError> {
    let s = &c.case.spec;
    let materials = &s.material;
    match (&s.eos, materials.is_empty()) {
        (Some(eos), true) => check_eos(c, "eos.", eos)?,
        (None, true) => {
            return Err(c.fail(
                "eos",
                "the case has no equation of state; add an [eos] table (one fluid) or [[material]] tables (two fluids)".into(),
            ));
        }
        (Some(_), false) => {
            return Err(c.fail(
                "eos",
                "give either [eos] (one fluid) or [[material]] tables, each with its own eos, not both; remove [eos]".into(),
            ));
        }
        (None, false) => {}
    }
    if materials.len() > 2 {
        return Err(c.fail(
            "material",
            format!(
                "the case names {} materials; the bi-fluid model holds two: keep two [[material]] tables",
                materials.len()
            ),
        ));
    }
    if !materials.is_empty() && s.viscosity.is_some() {
        return Err(c.fail(
            "viscosity",
            "with [[material]] tables each material has its own viscosity: remove [viscosity] and give each material nu = ...".into(),
        ));
    }
    for (k, m) in materials.iter().enumerate() {
        if m.name.trim().is_empty() {
            return Err(c.fail(
                &format!("material.{k}.name"),
                "is empty; name the material (e.g. \"water\")".into(),
            ));
        }
        if materials[..k].iter().any(|o| o.name == m.name) {
            return Err(c.fail(
                &format!("material.{k}.name"),
                format!(
                    "= {:?} names two materials; give each a different name",
                    m.name
                ),
            ));
        }
        check_eos(c, &format!("material.{k}.eos."), &m.eos)?;
        if let Some(nu) = m.nu {
            c.positive(
                &format!("material.{k}.nu"),
                nu,
                "the kinematic viscosity (m²/s; water 1e-6)",
            )?;
        }
    }
    let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
    let known = |key: &str, name: &Option<String>| {
        match name {
        None => Ok(()),
        Some(_) if names.is_empty() => Err(c.fail(
            key,
            "names a material but the case defines none; add [[material]] tables (name, eos) or remove the key".into(),
        )),
        Some(n) if names.contains(&n.as_str()) => Ok(()),
        Some(n) => Err(c.fail(
            key,
            format!("= {n:?} is not a [[material]]; the case defines {names:?}"),
        )),
    }
    };
    for (b, f) in s.fluid.iter().enumerate() {
        known(&format!("fluid.{b}.material"), &f.material)?;
        for (r, region) in f.region.iter().enumerate() {
            known(&format!("fluid.{b}.region.{r}.material"), &region.material)?;
        }
    }
    if materials.len() == 2 && s.scheme.gamma_variant == GammaVariantKind::Particle {
        return Err(c.fail(
            "scheme.gamma_variant",
            "= \"particle\" is not defined for two fluids (its density gradient crosses the interface); use \"pair\"".into(),
        ));
    }
    Ok(())
}

/// Checks a region's surface: finite, and a positive wavelength with any amplitude.
fn check_surface(c: &Checker<'_>, key: &str, surface: &SurfaceSpec) -> Result<(), CaseError> {
    if !surface.level.is_finite() || !surface.amplitude.is_finite() {
        return Err(c.fail(key, "level and amplitude must be finite numbers".into()));
    }
    match surface.wavelength {
        Some(l) => c.positive(&format!("{key}.wavelength"), l, "the wavelength"),
        None if surface.amplitude != 0.0 => Err(c.fail(
            key,
            "has an amplitude but no wavelength; add wavelength = ...".into(),
        )),
        None => Ok(()),
    }
}

/// Whether the `[[fluid]]` boxes fill the case's one closed tank, or, without walls, its
/// periodic box: the volume relaxation's condition (docs/theory.md §1.7). Boxes outside their
/// container are refused elsewhere, so their volumes summing to the container's is the test.
fn fills_its_container(s: &CaseSpec) -> bool {
    let volume = |lo: &[f64], hi: &[f64]| lo.iter().zip(hi).map(|(a, b)| b - a).product::<f64>();
    let periodic = s
        .domain
        .periodic
        .as_ref()
        .is_some_and(|p| p.iter().all(|&axis| axis));
    let container = match s.wall.as_slice() {
        [WallSpec::Tank { min, max, open, .. }] if open.is_empty() => volume(min, max),
        [] if periodic => volume(&s.domain.min, &s.domain.max),
        _ => return false,
    };
    let fluid: f64 = s.fluid.iter().map(|f| volume(&f.min, &f.max)).sum();
    (fluid / container - 1.0).abs() < 1e-9
}

/// Checks one `[[wall]]`: a box at least one spacing wide, sides of this dimension; or a plane
/// with the fluid on one side.
fn check_wall(c: &Checker<'_>, w: usize, wall: &WallSpec) -> Result<(), CaseError> {
    let s = &c.case.spec;
    let key = |k: &str| format!("wall.{w}.{k}");
    let (min, max) = match wall {
        WallSpec::Tank { min, max, .. } | WallSpec::Block { min, max, .. } => (min, max),
        WallSpec::Plane { through, .. } => return check_plane(c, w, through),
    };
    c.vector(&key("min"), min)?;
    c.vector(&key("max"), max)?;
    for a in 0..s.dimension {
        if max[a] - min[a] < s.resolution.dx {
            return Err(c.fail(
                &key("max"),
                format!(
                    "the wall box [{}, {}] along axis {a} is narrower than one spacing resolution.dx = {}; make max larger than min",
                    min[a], max[a], s.resolution.dx
                ),
            ));
        }
        // A block may run along a periodic axis (the floor of a periodic channel) if it spans
        // the whole period; a tank always has faces there.
        if s.domain.periodic.as_ref().is_some_and(|p| p[a]) {
            let spans = matches!(wall, WallSpec::Block { .. })
                && (min[a] - s.domain.min[a]).abs() < 1e-9 * s.resolution.dx
                && (max[a] - s.domain.max[a]).abs() < 1e-9 * s.resolution.dx;
            if !spans {
                return Err(c.fail(
                    &format!("wall.{w}"),
                    format!(
                        "axis {a} is periodic: only a block spanning the whole domain along it (min[{a}] = {}, max[{a}] = {}) may lie there; drop the axis from domain.periodic or span the block",
                        s.domain.min[a], s.domain.max[a]
                    ),
                ));
            }
        }
    }
    if let WallSpec::Tank { open, .. } = wall
        && let Some(side) = open.iter().find(|side| side.axis().0 >= s.dimension)
    {
        return Err(c.fail(
            &key("open"),
            format!(
                "a {} side does not exist in {} dimensions; list only x_min … y_max",
                ["x", "y", "z"][side.axis().0],
                s.dimension
            ),
        ));
    }
    Ok(())
}

/// A plane wall: D points of D coordinates that span a plane, not across a periodic axis, with
/// every fluid block on one side of it.
fn check_plane(c: &Checker<'_>, w: usize, through: &[Vec<f64>]) -> Result<(), CaseError> {
    let s = &c.case.spec;
    let d = s.dimension;
    let key = format!("wall.{w}.through");
    if through.len() != d {
        return Err(c.fail(
            &key,
            format!(
                "has {} points; a plane in {d} dimensions is given by {d} points",
                through.len()
            ),
        ));
    }
    for (k, point) in through.iter().enumerate() {
        c.vector(&format!("{key}.{k}"), point)?;
    }
    let Some(normal) = plane_normal(d, through) else {
        return Err(c.fail(
            &key,
            "the points do not span a plane (they coincide or lie on one line); move them apart"
                .to_string(),
        ));
    };
    if let Some(a) =
        (0..d).find(|&a| s.domain.periodic.as_ref().is_some_and(|p| p[a]) && normal[a].abs() > 1e-9)
    {
        return Err(c.fail(&key, format!("the plane crosses periodic axis {a}; make it parallel to that axis or drop the axis from domain.periodic")));
    }
    let depth = |x: &[f64]| {
        (0..d)
            .map(|a| (x[a] - through[0][a]) * normal[a])
            .sum::<f64>()
    };
    let tolerance = 1e-9 * s.resolution.dx;
    let mut sides = (false, false);
    for (b, f) in s.fluid.iter().enumerate() {
        for x in f.corners(d) {
            let depth = depth(&x);
            sides.0 |= depth > tolerance;
            sides.1 |= depth < -tolerance;
            if sides.0 && sides.1 {
                return Err(c.fail(&key, format!("the fluid lies on both sides of the plane (fluid.{b} reaches across it); a plane wall needs all the fluid on one side")));
            }
        }
    }
    Ok(())
}

/// The unit normal of a plane wall's points in `d` dimensions (crate::case::wall_lattice).
fn plane_normal(d: usize, through: &[Vec<f64>]) -> Option<Vec<f64>> {
    match d {
        2 => wall_lattice::plane_normal::<2>(through).map(|n| n.as_slice().to_vec()),
        _ => wall_lattice::plane_normal::<3>(through).map(|n| n.as_slice().to_vec()),
    }
}

/// Mirror planes meet at right angles or not at all (parallel): only then do the mirror images
/// of a corner tile it (crate::boundary::mirror).
fn check_mirror_angles(c: &Checker<'_>) -> Result<(), CaseError> {
    let s = &c.case.spec;
    let d = s.dimension;
    let mut normals: Vec<(usize, Vec<f64>)> = Vec::new();
    for (w, wall) in s.wall.iter().enumerate() {
        match wall {
            WallSpec::Plane { through, .. } => {
                let n = plane_normal(d, through);
                normals.extend(n.map(|n| (w, n)));
            }
            WallSpec::Tank {
                model: WallModel::Mirror,
                ..
            } => {
                normals.extend(
                    (0..d).map(|a| (w, (0..d).map(|b| if a == b { 1.0 } else { 0.0 }).collect())),
                );
            }
            _ => {}
        }
    }
    for (k, (w, n)) in normals.iter().enumerate() {
        for (v, m) in &normals[..k] {
            let cos = n.iter().zip(m).map(|(a, b)| a * b).sum::<f64>().abs();
            if cos > 1e-9 && cos < 1.0 - 1e-9 {
                return Err(c.fail(&format!("wall.{w}"), format!("mirror walls wall.{v} and wall.{w} meet at {:.1}°, but mirror images tile only right-angled corners; make them perpendicular or parallel, or use a tank of dummy particles (model = \"particles\")", cos.acos().to_degrees())));
            }
        }
    }
    Ok(())
}

/// Checks one `[[fluid]]` block and returns how many particles it creates.
fn check_block(c: &Checker<'_>, b: usize, f: &FluidSpec) -> Result<usize, CaseError> {
    let s = &c.case.spec;
    let d = s.dimension;
    let key = |k: &str| format!("fluid.{b}.{k}");
    c.vector(&key("min"), &f.min)?;
    c.vector(&key("max"), &f.max)?;
    let mut count = 1usize;
    for a in 0..d {
        let l = f.max[a] - f.min[a];
        if l <= 0.0 {
            return Err(c.fail(
                &key("max"),
                format!(
                    "the block is empty along axis {a} (max {} ≤ min {}); make max larger than min",
                    f.max[a], f.min[a]
                ),
            ));
        }
        let n = (l / s.resolution.dx).round() as usize;
        if n == 0 {
            return Err(c.fail(&key("max"), format!("the block is {l} wide along axis {a}, less than one spacing resolution.dx = {}; widen it or refine dx", s.resolution.dx)));
        }
        count = count.saturating_mul(n);
        let slack = 1e-9 * (s.domain.max[a] - s.domain.min[a]);
        if f.min[a] < s.domain.min[a] - slack || f.max[a] > s.domain.max[a] + slack {
            return Err(c.fail(
                &key("max"),
                format!(
                    "the block [{}, {}] along axis {a} puts particles outside the domain [{}, {}]; shrink the block or enlarge [domain]",
                    f.min[a], f.max[a], s.domain.min[a], s.domain.max[a]
                ),
            ));
        }
    }
    check_fields(c, &key(""), f.density, f.pressure, f.velocity.as_deref())?;
    for (r, region) in f.region.iter().enumerate() {
        let rk = format!("fluid.{b}.region.{r}.");
        c.vector(&format!("{rk}min"), &region.min)?;
        c.vector(&format!("{rk}max"), &region.max)?;
        check_fields(
            c,
            &rk,
            region.density,
            region.pressure,
            region.velocity.as_deref(),
        )?;
        for (name, surface) in [("above", &region.above), ("below", &region.below)] {
            if let Some(surface) = surface {
                check_surface(c, &format!("{rk}{name}"), surface)?;
            }
        }
    }
    // The 2D analytic profiles and their finite parameters.
    let two_dimensional = |name: &str| {
        if d == 2 {
            Ok(())
        } else {
            Err(c.fail(
                &key("profile"),
                format!("{name} is a 2D case; set dimension = 2"),
            ))
        }
    };
    let finite = |k: &str, v: f64, what: &str| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(c.fail(&key(k), format!("must be a finite {what}")))
        }
    };
    match &f.profile {
        Some(ProfileSpec::Hydrostatic { surface }) => {
            if s.gravity
                .as_ref()
                .is_none_or(|g| g.g.iter().all(|&x| x == 0.0))
            {
                return Err(c.fail(
                    &key("profile"),
                    "the hydrostatic profile needs gravity; add [gravity] g = [...]".to_string(),
                ));
            }
            if !surface.is_finite() {
                return Err(c.fail(
                    &key("profile.surface"),
                    "must be a finite height".to_string(),
                ));
            }
        }
        Some(ProfileSpec::RotatingPatch {
            omega,
            side,
            centre,
        }) => {
            two_dimensional("the rotating patch")?;
            c.positive(&key("profile.side"), *side, "the patch side")?;
            finite("profile.omega", *omega, "angular velocity")?;
            if let Some(centre) = centre {
                c.vector(&key("profile.centre"), centre)?;
            }
        }
        Some(ProfileSpec::TaylorGreen { speed, length }) => {
            two_dimensional("the Taylor–Green vortex")?;
            c.positive(&key("profile.length"), *length, "the vortex period")?;
            finite("profile.speed", *speed, "speed")?;
        }
        None => {}
    }
    Ok(count)
}

fn check_fields(
    c: &Checker<'_>,
    prefix: &str,
    density: Option<f64>,
    pressure: Option<f64>,
    velocity: Option<&[f64]>,
) -> Result<(), CaseError> {
    if density.is_some() && pressure.is_some() {
        return Err(c.fail(
            &format!("{prefix}pressure"),
            "give either density or pressure, not both".to_string(),
        ));
    }
    if let Some(rho) = density {
        c.positive(&format!("{prefix}density"), rho, "the density")?;
    }
    if let Some(p) = pressure
        && !p.is_finite()
    {
        return Err(c.fail(
            &format!("{prefix}pressure"),
            format!("= {p}: must be a finite number"),
        ));
    }
    if let Some(v) = velocity {
        c.vector(&format!("{prefix}velocity"), v)?;
    }
    Ok(())
}

/// Checks caller-given particles against the case (dimension, lengths, values, domain).
pub fn particles(case: &Case, input: &super::ParticleInput) -> Result<(), CaseError> {
    let d = case.spec.dimension;
    let fail = |key: &str, message: String| CaseError {
        file: case.source.clone(),
        line: None,
        key: Some(key.to_string()),
        message,
    };
    if case.spec.material.len() == 2 {
        return Err(fail(
            "positions",
            "particles given by arrays carry no material; a two-fluid case fills its [[fluid]] blocks".into(),
        ));
    }
    let len = input.positions.len();
    if len == 0 || !len.is_multiple_of(d) {
        return Err(fail(
            "positions",
            format!("needs shape (N, {d}) with N ≥ 1; got {len} numbers"),
        ));
    }
    let n = len / d;
    if n > MAX_PARTICLES {
        return Err(fail(
            "positions",
            format!("{n} particles exceed the limit of {MAX_PARTICLES}"),
        ));
    }
    let check = |key: &str,
                 values: &Option<Vec<f64>>,
                 per: usize,
                 positive: bool|
     -> Result<(), CaseError> {
        if let Some(v) = values {
            if v.len() != n * per {
                let shape = if per == 1 {
                    format!("({n},)")
                } else {
                    format!("({n}, {per})")
                };
                return Err(fail(
                    key,
                    format!(
                        "needs shape {shape} to match positions; got {} numbers",
                        v.len()
                    ),
                ));
            }
            if let Some((i, x)) = v
                .iter()
                .enumerate()
                .find(|(_, x)| !x.is_finite() || (positive && **x <= 0.0))
            {
                let what = if positive {
                    "a positive finite number"
                } else {
                    "a finite number"
                };
                return Err(fail(
                    key,
                    format!("entry {} is {x}; each must be {what}", i / per),
                ));
            }
        }
        Ok(())
    };
    check("positions", &Some(input.positions.clone()), d, false)?;
    check("velocity", &input.velocity, d, false)?;
    check("density", &input.density, 1, true)?;
    check("pressure", &input.pressure, 1, false)?;
    check("volume", &input.volume, 1, true)?;
    if input.density.is_some() && input.pressure.is_some() {
        return Err(fail(
            "pressure",
            "give either density or pressure, not both".to_string(),
        ));
    }
    let dom = &case.spec.domain;
    duplicates(case, &input.positions).map_or(Ok(()), |(i, j)| {
        Err(fail(
            "positions",
            format!(
                "particles {j} and {i} are at the same position (closer than 1e-6 resolution.dx); give each particle its own place"
            ),
        ))
    })?;
    for (i, x) in input.positions.chunks_exact(d).enumerate() {
        for a in 0..d {
            if x[a] < dom.min[a] || x[a] > dom.max[a] {
                return Err(fail(
                    "positions",
                    format!(
                        "particle {i} at {x:?} lies outside the domain [{:?}, {:?}]; move it or enlarge [domain]",
                        dom.min, dom.max
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The first pair of caller-given particles closer than 10⁻⁶ Δx, found through cells of size
/// Δx (only a cell's own particles and those of the cells beside it are compared).
fn duplicates(case: &Case, positions: &[f64]) -> Option<(usize, usize)> {
    let d = case.spec.dimension;
    let dx = case.spec.resolution.dx;
    let limit = (1e-6 * dx).powi(2);
    let cell = |x: &[f64]| -> Vec<i64> { x.iter().map(|v| (v / dx).floor() as i64).collect() };
    let mut cells: std::collections::HashMap<Vec<i64>, Vec<usize>> = Default::default();
    for (i, x) in positions.chunks_exact(d).enumerate() {
        cells.entry(cell(x)).or_default().push(i);
    }
    let near = |i: usize, j: usize| {
        let (a, b) = (
            &positions[i * d..(i + 1) * d],
            &positions[j * d..(j + 1) * d],
        );
        a.iter().zip(b).map(|(p, q)| (p - q).powi(2)).sum::<f64>() < limit
    };
    for (i, x) in positions.chunks_exact(d).enumerate() {
        let home = cell(x);
        // The 3^d cells around the particle's own.
        for offset in 0..3usize.pow(d as u32) {
            let key: Vec<i64> = (0..d)
                .map(|a| home[a] + (offset / 3usize.pow(a as u32) % 3) as i64 - 1)
                .collect();
            if let Some(j) = cells
                .get(&key)
                .and_then(|list| list.iter().copied().find(|&j| j < i && near(i, j)))
            {
                return Some((i, j));
            }
        }
    }
    None
}
