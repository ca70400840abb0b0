//! Where a parse error of the problem file is, and what it says in an engineer's words.
//!
//! Serde reads the entries of `[[actuators.entry]]` (internally tagged by `kind`) through a
//! buffer that drops the spans: every error inside them points at the first entry's header.
//! Such an entry is read again on its own, as the struct its `kind` names, straight from the
//! parsed document, whose spans are those of the file; the first entry that fails is the
//! one serde stopped at, and its error names the key. An error that still points at a
//! table (a tagged or untagged value buffered the same way) is moved to the key it names or
//! whose value it quotes.

use std::ops::Range;

use serde::Deserialize;
use toml::de::{DeTable, DeValue, ValueDeserializer};
use toml::Spanned;

use super::actuators::{ActuatorInput, PatchSetInput, StackSetInput};
use super::units::with_unit;
use super::{pair, ProblemError, SourceText, SpanMap};

/// Longest unknown key (characters) for which a near allowed key is looked for.
const SUGGEST_CHARS: usize = 64;

/// The problem-layer error for a serde error of the problem file.
pub(super) fn syntax_error(
    source: &SourceText,
    spans: &SpanMap,
    err: &toml::de::Error,
) -> ProblemError {
    let mut offset = err.span().map(|s| s.start);
    let mut message = err.message().to_string();
    let doc = DeTable::parse(&source.text).ok();
    if let (Some(doc), Some(at)) = (&doc, offset) {
        if let Some((span, entry_message)) = tagged_entry_error(doc.get_ref(), spans, at) {
            offset = span.map(|s| s.start);
            message = entry_message;
        }
    }
    let mut field = offset
        .and_then(|o| spans.path_at(o))
        .filter(|path| doc.is_some() || key_on_line(source, spans, path, offset))
        .unwrap_or("(top level)")
        .to_string();
    if let Some(doc) = &doc {
        if let Some((path, span)) = key_inside(doc.get_ref(), spans, &field, &message) {
            field = path;
            offset = Some(span.start);
        }
    }
    ProblemError::Syntax {
        // An error without a span (a missing top-level key) is at the top of the file.
        location: source.location(Some(offset.unwrap_or(0))),
        message: plain_message(&message, &field),
        field,
    }
}

/// Whether the key at `path` is written on the line of `offset`: the spans of a text that
/// does not parse are those of what the parser recovered, and name a key only there.
fn key_on_line(source: &SourceText, spans: &SpanMap, path: &str, offset: Option<usize>) -> bool {
    let line = |o: usize| source.line_column(o).0;
    match (spans.key_span(path), offset) {
        (Some(key), Some(at)) => line(key.start) == line(at),
        _ => false,
    }
}

/// The error of the first `[[actuators.entry]]` entry that does not read as the struct its
/// `kind` names, when the error at `offset` is within that array: its span and message.
fn tagged_entry_error(
    doc: &DeTable<'_>,
    spans: &SpanMap,
    offset: usize,
) -> Option<(Option<Range<usize>>, String)> {
    let at = spans.path_at(offset)?;
    if at != "actuators.entry" && !at.starts_with("actuators.entry[") {
        return None;
    }
    let entries = doc.get("actuators")?.get_ref().get("entry")?.get_ref();
    let DeValue::Array(entries) = entries else {
        return None;
    };
    for entry in entries.iter() {
        let DeValue::Table(table) = entry.get_ref() else {
            return None;
        };
        let kind = table.get("kind");
        let fields: DeTable<'_> = table
            .iter()
            .filter(|(k, _)| k.get_ref() != "kind")
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        let fields = Spanned::new(entry.span(), DeValue::Table(fields));
        if let Some(name) = kind.and_then(|k| k.get_ref().as_str()) {
            match read_actuator(name, fields) {
                Some(Ok(())) => continue,
                Some(Err(e)) => return Some((e.span(), e.message().to_string())),
                None => {}
            }
        }
        // No kind, or not one: serde's own message, at the kind or the entry.
        let err = ActuatorInput::deserialize(ValueDeserializer::from(entry.clone())).err()?;
        let span = kind.map_or_else(|| entry.span(), Spanned::span);
        return Some((Some(span), err.message().to_string()));
    }
    None
}

/// Reads one catalogue entry (without its `kind`) as the struct of that kind; `None` for a
/// kind that is not one (serde's own error says so at the `kind` key).
fn read_actuator(kind: &str, entry: Spanned<DeValue<'_>>) -> Option<Result<(), toml::de::Error>> {
    let de = ValueDeserializer::from(entry);
    match kind {
        "wheel_patches" => Some(PatchSetInput::deserialize(de).map(drop)),
        "rail_stack" => Some(StackSetInput::deserialize(de).map(drop)),
        _ => None,
    }
}

/// For an error located at a table (`field`), the key inside it the message is about: the
/// unknown key it names, or the one key whose value it quotes as found.
fn key_inside(
    doc: &DeTable<'_>,
    spans: &SpanMap,
    field: &str,
    message: &str,
) -> Option<(String, Range<usize>)> {
    let DeValue::Table(table) = value_at(doc, field)?.get_ref() else {
        return None;
    };
    let keyed = |key: &str| {
        let path = format!("{field}.{key}");
        let span = spans.key_span(&path)?;
        Some((path, span))
    };
    if let Some(rest) = message.strip_prefix("unknown field `") {
        return keyed(rest.split('`').next()?);
    }
    if let Some(count) = message.strip_prefix(&format!("expected {}, found ", pair::EXPECTED)) {
        // A range of the wrong length: the one array of that length.
        let count: usize = count.parse().ok()?;
        let mut matching = table
            .iter()
            .filter(|(_, value)| value.get_ref().as_array().is_some_and(|a| a.len() == count));
        let (key, _) = matching.next()?;
        return match matching.next() {
            Some(_) => None,
            None => keyed(key.get_ref()),
        };
    }
    let found = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))?;
    let found = &found[..found.rfind(", expected ")?];
    let mut matching = table
        .iter()
        .filter(|(_, value)| quoted_as(value.get_ref()).is_some_and(|q| q == found));
    let (key, _) = matching.next()?;
    if matching.next().is_some() {
        return None;
    }
    keyed(key.get_ref())
}

/// A scalar value as serde's messages quote what they found (`string "x"`, `integer `5``).
fn quoted_as(value: &DeValue<'_>) -> Option<String> {
    match value {
        DeValue::String(s) => Some(format!("string {s:?}")),
        DeValue::Integer(i) => Some(format!("integer `{}`", i.as_str())),
        DeValue::Float(f) => Some(format!("floating point `{}`", f.as_str())),
        DeValue::Boolean(b) => Some(format!("boolean `{b}`")),
        _ => None,
    }
}

/// The value at a dotted key path with `[i]` indices (`actuators.entry[1].drive`).
fn value_at<'a, 'i>(doc: &'a DeTable<'i>, path: &str) -> Option<&'a Spanned<DeValue<'i>>> {
    let mut table = doc;
    let mut found = None;
    for key in path.split('.') {
        let (name, indices) = key.split_once('[').unwrap_or((key, ""));
        let mut value = table.get(name)?;
        for index in indices.split('[').filter(|s| !s.is_empty()) {
            let i: usize = index.trim_end_matches(']').parse().ok()?;
            value = value.get_ref().as_array()?.get(i)?;
        }
        found = Some(value);
        if let DeValue::Table(inner) = value.get_ref() {
            table = inner;
        }
    }
    found
}

/// Rewrites serde's message into what an engineer expects: Rust type names as words, the
/// key's unit, what was expected before what was found, and the nearest allowed name for
/// an unknown one.
pub(super) fn plain_message(message: &str, field: &str) -> String {
    let mut message = message
        .trim()
        .replace("expected f64", "expected a number")
        .replace("expected f32", "expected a number")
        .replace("expected variant identifier", "expected a name (string)");
    for whole in ["u8", "u16", "u32", "u64", "usize"] {
        message = message.replace(
            &format!("expected {whole}"),
            "expected a whole number (0 or more)",
        );
    }
    for whole in ["i8", "i16", "i32", "i64", "isize"] {
        message = message.replace(&format!("expected {whole}"), "expected a whole number");
    }
    for quantity in ["a number", pair::EXPECTED] {
        let phrase = format!("expected {quantity}");
        if message.contains(&phrase) {
            message = message.replacen(&phrase, &with_unit(&phrase, field), 1);
            break;
        }
    }
    let found_first = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "));
    if let Some(rest) = found_first {
        if let Some(cut) = rest.rfind(", expected ") {
            let (found, expected) = (&rest[..cut], &rest[cut + ", ".len()..]);
            message = format!("{expected}, found {found}");
        }
    }
    if let Some(near) = suggestion(&message) {
        message.push_str(&format!("; did you mean `{near}`?"));
    }
    message
}

/// The allowed name nearest an unknown field or variant, if one is near enough to be a
/// misspelling (an edit distance of at most a third of its length, and at least 2).
fn suggestion(message: &str) -> Option<String> {
    let rest = message
        .strip_prefix("unknown field `")
        .or_else(|| message.strip_prefix("unknown variant `"))?;
    let (unknown, allowed) = rest.split_once('`')?;
    if unknown.chars().count() > SUGGEST_CHARS {
        return None;
    }
    let allowed = allowed.split_once("expected")?.1;
    let limit = (unknown.chars().count() / 3).max(2);
    allowed
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|name| (edit_distance(unknown, name), name))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, name)| name.to_string())
}

/// Levenshtein distance of two names, in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (row[j + 1] + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_put_the_expected_first_with_the_unit() {
        assert_eq!(
            plain_message(
                "invalid type: string \"a\", expected f64",
                "radiation.band_hz[0]"
            ),
            "expected a number in Hz, found string \"a\""
        );
        assert_eq!(
            plain_message(
                "invalid type: string \"x\", expected u32",
                "wheel.mesh.max_nodal_diameters"
            ),
            "expected a whole number (0 or more), found string \"x\""
        );
        assert_eq!(
            plain_message(
                "expected 2 values [min, max], found 3",
                "actuators.entry[0].voltage_range"
            ),
            "expected 2 values [min, max] in V, found 3"
        );
    }

    #[test]
    fn a_misspelt_name_gets_the_nearest_allowed_one() {
        let msg = plain_message(
            "unknown field `rim_thicknes`, expected one of `rim_width`, `rim_thickness`",
            "wheel.geometry.rim_thicknes",
        );
        assert!(msg.ends_with("; did you mean `rim_thickness`?"), "{msg}");
        let msg = plain_message(
            "unknown variant `wheel_patchez`, expected `wheel_patches` or `rail_stack`",
            "actuators.entry[1].kind",
        );
        assert!(msg.ends_with("did you mean `wheel_patches`?"), "{msg}");
        let msg = plain_message("unknown field `foo`, expected `count` or `first_deg`", "x");
        assert!(!msg.contains("did you mean"), "{msg}");
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn every_catalogue_kind_of_the_case_study_is_read_again() {
        let doc = DeTable::parse(super::super::CASE_STUDY_TOML).expect("parses");
        let entries = doc.get_ref()["actuators"].get_ref()["entry"].get_ref();
        let entries = entries.as_array().expect("array of tables");
        let mut kinds = Vec::new();
        for entry in entries.iter() {
            let kind = entry.get_ref()["kind"].get_ref().as_str().expect("kind");
            let fields: DeTable<'_> = entry
                .get_ref()
                .as_table()
                .expect("table")
                .iter()
                .filter(|(k, _)| k.get_ref() != "kind")
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect();
            let read = read_actuator(kind, Spanned::new(entry.span(), DeValue::Table(fields)));
            assert!(matches!(read, Some(Ok(()))), "{kind}: {read:?}");
            kinds.push(kind);
        }
        assert!(kinds.contains(&"wheel_patches") && kinds.contains(&"rail_stack"));
    }
}
