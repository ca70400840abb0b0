//! The values a problem file states as calibrated: a key whose line comment says
//! "calibrated". A calibrated value must say in the problem file what was calibrated, to
//! what, and why; the report lists these so that a reader sees which figures rest on them.

/// One value the problem file marks as calibrated.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CalibratedValue {
    /// Key path, e.g. `wheel.geometry.rim_thickness`.
    pub key: String,
    /// The value as written.
    pub value: String,
    /// The line's comment (what was calibrated, to what).
    pub note: String,
    /// Line number, from 1.
    pub line: usize,
}

/// Every `key = value  # ... calibrated ...` line of a TOML text, with its table's key path
/// (`[table]` and `[[array]]` headers; an array's entries are numbered from 0, as the
/// problem's error messages number them).
pub fn calibrated_values(text: &str) -> Vec<CalibratedValue> {
    let mut table = String::new();
    let mut entries: Vec<(String, usize)> = Vec::new();
    let mut out = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(name) = line.strip_prefix("[[").and_then(|l| l.split("]]").next()) {
            let name = name.trim().to_string();
            let index = match entries.iter_mut().find(|(k, _)| *k == name) {
                Some((_, count)) => {
                    *count += 1;
                    *count - 1
                }
                None => {
                    entries.push((name.clone(), 1));
                    0
                }
            };
            table = format!("{name}[{index}]");
            continue;
        }
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.split(']').next()) {
            table = name.trim().to_string();
            continue;
        }
        // A comment outside a string: the first `#` after the value (values here are
        // numbers, names and ranges; a `#` inside a quoted value is not a comment).
        let Some((assignment, comment)) = split_comment(line) else {
            continue;
        };
        if !comment.to_ascii_lowercase().contains("calibrated") {
            continue;
        }
        let Some((key, value)) = assignment.split_once('=') else {
            continue;
        };
        let key = key.trim().trim_matches('"');
        if key.is_empty() {
            continue;
        }
        out.push(CalibratedValue {
            key: if table.is_empty() {
                key.to_string()
            } else {
                format!("{table}.{key}")
            },
            value: value.trim().to_string(),
            note: comment.trim().to_string(),
            line: n + 1,
        });
    }
    out
}

/// The line split at its comment's `#` (outside double or single quotes).
fn split_comment(line: &str) -> Option<(&str, &str)> {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '#') => return Some((&line[..i], &line[i + 1..])),
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_key_path_and_note_of_a_calibrated_line() {
        let text = "name = \"a # b\"  # not this\n[wheel.geometry]\nrim_width = 0.135 # m\n\
                    rim_thickness = 0.075  # m, calibrated to the squeal\n\
                    [[actuators.entry]]\nx = 1\n[[actuators.entry]]\nlength = 2 # Calibrated\n";
        let found = calibrated_values(text);
        assert_eq!(found.len(), 2, "{found:?}");
        assert_eq!(found[0].key, "wheel.geometry.rim_thickness");
        assert_eq!(found[0].value, "0.075");
        assert_eq!(found[0].note, "m, calibrated to the squeal");
        assert_eq!(found[0].line, 4);
        assert_eq!(found[1].key, "actuators.entry[1].length");
    }
}
