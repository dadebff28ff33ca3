//! Maps between byte offsets, lines and dotted keys of a TOML text, so that errors found after
//! parsing (by validation) can still point at a line of the user's file.

/// 1-based line containing byte `offset`.
pub fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Dotted key of every line that holds a header or a `key = value` entry.
fn keyed_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut prefix = String::new();
    // Counters of arrays of tables, by their dotted path (with indices of enclosing arrays).
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if let Some(inner) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
            let path = resolve(inner.trim(), &counts, false);
            let n = counts.entry(path.clone()).or_insert(0);
            prefix = format!("{path}.{n}");
            *n += 1;
            out.push((k + 1, prefix.clone()));
        } else if let Some(inner) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            prefix = resolve(inner.trim(), &counts, true);
            out.push((k + 1, prefix.clone()));
        } else if let Some((key, _)) = line.split_once('=') {
            let key = key.trim().trim_matches('"');
            let full = if prefix.is_empty() {
                key.to_string()
            } else {
                format!("{prefix}.{key}")
            };
            out.push((k + 1, full));
        }
    }
    out
}

/// `fluid.region` inside the second `[[fluid]]` becomes `fluid.1.region`; the last part is
/// indexed only for plain `[table]` headers (an `[[array]]` header adds a new entry instead).
fn resolve(
    header: &str,
    counts: &std::collections::HashMap<String, usize>,
    index_last: bool,
) -> String {
    let mut path = String::new();
    let parts: Vec<&str> = header.split('.').collect();
    for (k, part) in parts.iter().enumerate() {
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(part.trim());
        if k + 1 == parts.len() && !index_last {
            break;
        }
        if let Some(n) = counts.get(&path) {
            path = format!("{path}.{}", n.saturating_sub(1));
        }
    }
    path
}

/// Dotted key defined on `line`, if any.
pub fn key_at(text: &str, line: usize) -> Option<String> {
    keyed_lines(text)
        .into_iter()
        .find(|(l, _)| *l == line)
        .map(|(_, k)| k)
}

/// Line where `key` (or, failing that, its closest enclosing key) is written.
pub fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let lines = keyed_lines(text);
    let mut probe = key.to_string();
    loop {
        if let Some((l, _)) = lines.iter().find(|(_, k)| *k == probe) {
            return Some(*l);
        }
        probe = probe.rsplit_once('.')?.0.to_string();
    }
}
