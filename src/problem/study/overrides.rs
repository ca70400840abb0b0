//! Key paths of a problem file (`operating.speed_kmh`, `actuators.entry[0].length`) and
//! the override of one value in the document tree of a problem file.

use toml::{Table, Value};

/// One step of a key path: a key, then the indices into the arrays it holds.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Step<'a> {
    key: &'a str,
    indices: Vec<usize>,
}

/// The steps of a key path; `None` for a path that is not one (an empty key, a bad index).
fn steps(path: &str) -> Option<Vec<Step<'_>>> {
    path.split('.')
        .map(|part| {
            let (key, rest) = part.split_once('[').map_or((part, ""), |(k, r)| (k, r));
            if key.is_empty() {
                return None;
            }
            let mut indices = Vec::new();
            if !rest.is_empty() {
                for index in format!("[{rest}").split('[').skip(1) {
                    indices.push(index.strip_suffix(']')?.parse().ok()?);
                }
            }
            Some(Step { key, indices })
        })
        .collect()
}

/// Whether a text is a key path: dot-separated keys, each optionally followed by `[i]`.
pub fn is_key_path(path: &str) -> bool {
    steps(path).is_some()
}

/// The value at a key path of a document, if it is there.
pub fn value_at<'a>(doc: &'a Table, path: &str) -> Option<&'a Value> {
    let mut table = doc;
    let mut found = None;
    for step in steps(path)? {
        let mut value = table.get(step.key)?;
        for &i in &step.indices {
            value = value.as_array()?.get(i)?;
        }
        found = Some(value);
        if let Value::Table(inner) = value {
            table = inner;
        }
    }
    found
}

/// Sets the value at `path` in `doc`: tables on the way that the document does not have
/// are created (the problem loader then judges the keys); an array entry must be there.
/// A number where the document has a floating-point number is made one (`radius = 150`
/// reads as 150.0). The error says why the path cannot hold a value.
pub fn set(doc: &mut Table, path: &str, value: Value) -> Result<(), String> {
    let steps = steps(path).ok_or_else(|| {
        format!("`{path}` is not a key path (keys separated by dots, `entry[0]` for an entry)")
    })?;
    let mut table = doc;
    let mut walked = String::new();
    let last = steps.len() - 1;
    for (n, step) in steps.iter().enumerate() {
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(step.key);
        if n == last && step.indices.is_empty() {
            let value = match (table.get(step.key), value) {
                (Some(Value::Float(_)), Value::Integer(i)) => Value::Float(i as f64),
                (_, value) => value,
            };
            table.insert(step.key.to_string(), value);
            return Ok(());
        }
        let mut slot = table
            .entry(step.key.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        for (k, &i) in step.indices.iter().enumerate() {
            let Value::Array(items) = slot else {
                return Err(format!("`{walked}` is not an array in the base problem"));
            };
            let count = items.len();
            slot = items.get_mut(i).ok_or_else(|| {
                format!("`{walked}` has {count} entries in the base problem, no [{i}]")
            })?;
            walked.push_str(&format!("[{i}]"));
            if n == last && k + 1 == step.indices.len() {
                *slot = value;
                return Ok(());
            }
        }
        table = match slot {
            Value::Table(inner) => inner,
            other => {
                return Err(format!(
                    "`{walked}` is a {} in the base problem, not a table of keys",
                    other.type_str()
                ))
            }
        };
    }
    Ok(())
}

/// A cell of a variant table read as the value its key takes: the type of the base
/// problem's value at `path` where it has one (a number must read as a number), else a
/// TOML literal (number, boolean, array), else the text as a string. The error says what
/// was expected.
pub fn cell_value(base: &Table, path: &str, cell: &str) -> Result<Value, String> {
    let number = || -> Option<f64> { cell.parse::<f64>().ok() };
    match value_at(base, path) {
        Some(Value::Float(_)) => number()
            .map(Value::Float)
            .ok_or_else(|| "expected a number".to_string()),
        Some(Value::Integer(_)) => cell
            .parse::<i64>()
            .map(Value::Integer)
            .map_err(|_| "expected a whole number".to_string()),
        Some(Value::Boolean(_)) => cell
            .parse::<bool>()
            .map(Value::Boolean)
            .map_err(|_| "expected true or false".to_string()),
        Some(Value::String(_)) => Ok(Value::String(unquoted(cell).to_string())),
        _ => Ok(literal(cell).unwrap_or_else(|| Value::String(unquoted(cell).to_string()))),
    }
}

/// A cell as a TOML literal (`60`, `0.3`, `true`, `[50.0, 5000.0]`, `"text"`).
fn literal(cell: &str) -> Option<Value> {
    let doc: Table = toml::from_str(&format!("v = {cell}")).ok()?;
    doc.get("v").cloned()
}

/// A cell without the double quotes around it, if it has them.
fn unquoted(cell: &str) -> &str {
    cell.strip_prefix('"')
        .and_then(|c| c.strip_suffix('"'))
        .unwrap_or(cell)
}

/// A value as the message of an override quotes it (`60.0`, `"text"`).
pub fn show(value: &Value) -> String {
    match value {
        Value::Float(f) => super::super::fmt_number(*f),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Table {
        toml::from_str(
            "[operating]\nspeed_kmh = 45.0\n[[actuators.entry]]\nname = \"a\"\nlength = 0.1\n\
             [design]\nactuators = [\"a\"]\nseed = 3\n",
        )
        .expect("parses")
    }

    #[test]
    fn a_key_path_reaches_tables_and_array_entries() {
        let mut d = doc();
        set(&mut d, "operating.speed_kmh", Value::Integer(60)).expect("set");
        assert_eq!(
            value_at(&d, "operating.speed_kmh"),
            Some(&Value::Float(60.0))
        );
        set(&mut d, "actuators.entry[0].length", Value::Float(0.2)).expect("set");
        assert_eq!(
            value_at(&d, "actuators.entry[0].length"),
            Some(&Value::Float(0.2))
        );
        set(&mut d, "robust.statistic", Value::String("worst".into())).expect("new table");
        assert!(value_at(&d, "robust.statistic").is_some());
        set(&mut d, "design.actuators[0]", Value::String("b".into())).expect("array item");
        assert_eq!(
            value_at(&d, "design.actuators[0]"),
            Some(&Value::String("b".into()))
        );
    }

    #[test]
    fn a_path_the_document_cannot_hold_says_why() {
        let mut d = doc();
        let e = set(&mut d, "operating.speed_kmh.x", Value::Integer(1)).expect_err("a number");
        assert!(e.contains("`operating.speed_kmh` is a float"), "{e}");
        let e = set(&mut d, "actuators.entry[3].length", Value::Integer(1)).expect_err("no [3]");
        assert!(e.contains("has 1 entries"), "{e}");
        assert!(set(&mut d, "operating..x", Value::Integer(1)).is_err());
        assert!(!is_key_path("a[x]") && is_key_path("a.b[2].c"));
    }

    #[test]
    fn a_cell_reads_as_the_type_of_the_base_value() {
        let d = doc();
        assert_eq!(
            cell_value(&d, "operating.speed_kmh", "60"),
            Ok(Value::Float(60.0))
        );
        assert!(cell_value(&d, "operating.speed_kmh", "fast").is_err());
        assert!(cell_value(&d, "design.seed", "1.5").is_err());
        assert_eq!(
            cell_value(&d, "contact.friction.mu_static", "0.3"),
            Ok(Value::Float(0.3))
        );
        assert_eq!(
            cell_value(&d, "actuators.entry[0].name", "b"),
            Ok(Value::String("b".into()))
        );
    }
}
