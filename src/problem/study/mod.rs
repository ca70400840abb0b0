//! The study file (`dither-opt study STUDY.toml`): a base problem and its variants, one per
//! curve, vehicle or condition of a network.
//!
//! ```toml
//! name = "network"                      # optional; default the file's stem
//! description = "..."                   # optional
//! base = "paper-r220-freight.toml"      # relative to the study file
//! table = "curves.csv"                  # optional: one variant per row
//!
//! [run]                                 # optional: what every variant's run does
//! budget = 60                           # evaluations (default: the problem's own)
//! sweeps = true                         # default true
//! sensitivity = true                    # default true
//!
//! [[variant]]
//! name = "r150-fast"
//! set = { "operating.curve.radius" = 150.0, "operating.speed_kmh" = 60.0 }
//! ```
//!
//! A key of `set` is a key path of the problem file (`contact.friction.mu_static`,
//! `actuators.entry[0].length`; nested tables are key paths too). The table's header is
//! `name` and key paths; a cell reads as the type of the base problem's value at its key
//! (a number must be one). Each variant is the base document with its values set, parsed
//! and checked by the problem loader exactly like a problem file; relative data-file paths
//! are made absolute, so that the variant's file works from anywhere. An error names the
//! study row (the line of the inline row, or of the table) and the key.

mod overrides;
mod table;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use toml::{Table, Value};

use super::{locate, LoadedProblem, Location, ProblemError, SourceText, SpanMap};

pub use overrides::is_key_path;

/// Names a variant cannot have: the study's own folders in its output dir.
pub const RESERVED_NAMES: [&str; 2] = ["problems", "slurm"];

/// Longest variant name, characters (it names a folder).
pub const MAX_VARIANT_NAME_CHARS: usize = 100;

/// The data-file keys of a problem: a relative path is made absolute in a variant.
const DATA_FILE_KEYS: [&str; 2] = ["wheel.modal_file", "track.receptance_file"];

/// The study file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyInput {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: String,
    base: String,
    #[serde(default)]
    table: Option<String>,
    #[serde(default)]
    run: RunSettings,
    #[serde(default)]
    variant: Vec<VariantInput>,
}

/// One `[[variant]]` row.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VariantInput {
    name: String,
    #[serde(default)]
    set: Table,
}

/// What every variant's run does (`[run]`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSettings {
    /// Evaluation budget of each run (`run --budget`); default the problem's own.
    #[serde(default)]
    pub budget: Option<u64>,
    /// The one-parameter sweeps (`run --no-sweeps` when false).
    #[serde(default = "yes")]
    pub sweeps: bool,
    /// The sensitivity study and the quench margins (`run --no-sensitivity` when false).
    #[serde(default = "yes")]
    pub sensitivity: bool,
    /// The quench margins, with the sensitivity study (`run --no-margins` when false).
    #[serde(default = "yes")]
    pub margins: bool,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            budget: None,
            sweeps: true,
            sensitivity: true,
            margins: true,
        }
    }
}

fn yes() -> bool {
    true
}

/// One value a variant sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The key path (`operating.speed_kmh`).
    pub key: String,
    /// The value as written in the variant's file.
    pub value: String,
    /// Where the row sets it (the key in the study file, the cell in the table).
    pub location: Location,
}

/// A variant: a complete, checked problem.
#[derive(Debug, Clone)]
pub struct Variant {
    /// The variant's name (unique in the study; it names the result folder).
    pub name: String,
    /// Where its row is (study file or table, line).
    pub origin: Location,
    /// The values it sets, in the row's order.
    pub overrides: Vec<Override>,
    /// The variant's problem file.
    pub text: String,
    /// SHA-256 of `text`, lower-case hex (the `problem_sha256` of its run).
    pub hash: String,
}

/// A study that parsed and whose every variant passed the problem loader.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study's name.
    pub name: String,
    /// What it is.
    pub description: String,
    /// The study file.
    pub source: SourceText,
    /// The base problem file.
    pub base: PathBuf,
    /// What every variant's run does.
    pub run: RunSettings,
    /// The variants: the inline rows in file order, then the table's rows.
    pub variants: Vec<Variant>,
}

/// A row before its problem is built.
struct Row {
    name: String,
    name_location: Location,
    origin: Location,
    sets: Vec<(String, Value, Location)>,
}

impl Study {
    /// Reads a study file, its base problem and its table, and builds and checks every
    /// variant. The first bad input is the error; nothing is returned half-checked.
    // ProblemError is the problem layer's one error type (its size is shared by every loader).
    #[allow(clippy::result_large_err)]
    pub fn load(path: &Path) -> Result<Self, ProblemError> {
        let source = SourceText::read(path)?;
        let spans = SpanMap::build(&source.text);
        let input: StudyInput = toml::from_str(&source.text)
            .map_err(|err| locate::syntax_error(&source, &spans, &err))?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let at = |key: &str| source.location(spans.span(key).map(|s| s.start));
        let key_at = |key: &str| {
            source.location(
                spans
                    .key_span(key)
                    .or_else(|| spans.span(key))
                    .map(|s| s.start),
            )
        };
        let invalid = |key: &str, expected: &str, found: String| ProblemError::Invalid {
            location: at(key),
            field: key.to_string(),
            expected: expected.to_string(),
            found,
        };
        if input.run.budget == Some(0) {
            return Err(invalid(
                "run.budget",
                "a count of at least 1 evaluation",
                "0".into(),
            ));
        }
        let base_path = dir.join(&input.base);
        let base_source = SourceText::read(&base_path).map_err(|e| match e {
            ProblemError::Io { file, source } => invalid(
                "base",
                "a readable problem file (a path relative to the study file)",
                format!("{} ({source})", file.display()),
            ),
            other => other,
        })?;
        let base_dir = base_path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        // The base must be a problem on its own: its errors are located in its own file.
        let base = LoadedProblem::from_source(base_source.clone(), base_dir.clone())?;
        let base_doc: Table = toml::from_str(&base_source.text)
            .map_err(|err| locate::syntax_error(&base_source, &base.spans, &err))?;

        let mut rows = Vec::new();
        for (i, v) in input.variant.iter().enumerate() {
            let row_key = format!("variant[{i}]");
            let mut sets = Vec::new();
            flatten(&v.set, "", &mut sets);
            let mut located = Vec::new();
            for (key, value) in sets {
                let field = format!("{row_key}.set.{key}");
                if !is_key_path(&key) {
                    return Err(invalid(
                        &field,
                        "a key path of the problem file (`operating.speed_kmh`, `actuators.entry[0].length`)",
                        format!("`{key}`"),
                    ));
                }
                located.push((key, value, key_at(&field)));
            }
            rows.push(Row {
                name: v.name.clone(),
                name_location: at(&format!("{row_key}.name")),
                origin: key_at(&format!("{row_key}.name")),
                sets: located,
            });
        }
        if let Some(table_path) = &input.table {
            rows.extend(table_rows(&dir.join(table_path), &base_doc, &invalid)?);
        }
        if rows.is_empty() {
            return Err(ProblemError::Invalid {
                location: source.location(Some(0)),
                field: "variant".into(),
                expected: "at least one variant ([[variant]] rows or a `table`)".into(),
                found: "none".into(),
            });
        }
        check_names(&rows)?;

        let base_name = base.problem.name.clone();
        let mut variants = Vec::with_capacity(rows.len());
        for row in rows {
            variants.push(build_variant(
                row, &base_doc, &base_name, &base_dir, &source,
            )?);
        }
        let name = input.name.unwrap_or_else(|| {
            path.file_stem()
                .map_or_else(|| "study".into(), |s| s.to_string_lossy().into_owned())
        });
        Ok(Self {
            name,
            description: input.description,
            source,
            base: base_path,
            run: input.run,
            variants,
        })
    }

    /// The variant of this name.
    pub fn variant(&self, name: &str) -> Option<&Variant> {
        self.variants.iter().find(|v| v.name == name)
    }
}

/// The leaf values of a `set` table as (key path, value): a nested table is keys too.
fn flatten(table: &Table, prefix: &str, out: &mut Vec<(String, Value)>) {
    for (key, value) in table {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match value {
            Value::Table(inner) if !inner.is_empty() => flatten(inner, &path, out),
            other => out.push((path, other.clone())),
        }
    }
}

/// The rows of the variant table: each cell read as its key's type in the base problem.
#[allow(clippy::result_large_err)]
fn table_rows(
    path: &Path,
    base: &Table,
    invalid: &dyn Fn(&str, &str, String) -> ProblemError,
) -> Result<Vec<Row>, ProblemError> {
    let source = SourceText::read(path).map_err(|e| match e {
        ProblemError::Io { file, source } => invalid(
            "table",
            "a readable CSV table of variants (a path relative to the study file)",
            format!("{} ({source})", file.display()),
        ),
        other => other,
    })?;
    let parsed = table::parse(&source.text, is_key_path).map_err(|e| ProblemError::Syntax {
        location: e.location(&source),
        field: "table".into(),
        message: e.message.clone(),
    })?;
    let mut rows = Vec::with_capacity(parsed.len());
    for row in parsed {
        let name = row.name.text.clone();
        let mut sets = Vec::with_capacity(row.cells.len());
        for (key, cell) in row.cells {
            let location = source.location_at(row.line, Some(cell.column));
            let value = overrides::cell_value(base, &key, &cell.text).map_err(|expected| {
                ProblemError::Variant {
                    location: location.clone(),
                    variant: name.clone(),
                    field: key.clone(),
                    message: format!(
                        "{}, found \"{}\"",
                        super::units::with_unit(&expected, &key),
                        cell.text
                    ),
                }
            })?;
            sets.push((key, value, location));
        }
        rows.push(Row {
            name,
            name_location: source.location_at(row.line, Some(row.name.column)),
            origin: source.location_at(row.line, None),
            sets,
        });
    }
    Ok(rows)
}

/// Every name is a plain folder name, not a reserved one, and no other row has it.
#[allow(clippy::result_large_err)]
fn check_names(rows: &[Row]) -> Result<(), ProblemError> {
    for (i, row) in rows.iter().enumerate() {
        let bad = |message: String| ProblemError::Variant {
            location: row.name_location.clone(),
            variant: row.name.clone(),
            field: "name".into(),
            message,
        };
        let plain = !row.name.is_empty()
            && !row.name.starts_with('.')
            && row.name.chars().count() <= MAX_VARIANT_NAME_CHARS
            && row
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
        if !plain {
            return Err(bad(format!(
                "expected a name of 1 to {MAX_VARIANT_NAME_CHARS} letters, digits, `-`, `_` \
                 or `.`, not starting with `.` (it names the variant's result folder), found \
                 \"{}\"",
                row.name
            )));
        }
        if RESERVED_NAMES.contains(&row.name.as_str()) {
            return Err(bad(format!(
                "expected a name other than {} (the study's own folders), found \"{}\"",
                RESERVED_NAMES.join(" and "),
                row.name
            )));
        }
        if let Some(first) = rows[..i].iter().find(|r| r.name == row.name) {
            return Err(bad(format!(
                "expected a name no other variant has, found \"{}\" again (first at {})",
                row.name, first.name_location
            )));
        }
    }
    Ok(())
}

/// The base document with the row's values set, as a problem file, checked by the loader.
#[allow(clippy::result_large_err)]
fn build_variant(
    row: Row,
    base: &Table,
    base_name: &str,
    base_dir: &Path,
    study: &SourceText,
) -> Result<Variant, ProblemError> {
    let mut doc = base.clone();
    doc.insert(
        "name".into(),
        Value::String(format!("{base_name}-{}", row.name)),
    );
    let mut overrides = Vec::with_capacity(row.sets.len());
    for (key, value, location) in row.sets {
        let shown = overrides::show(&value);
        overrides::set(&mut doc, &key, value).map_err(|message| ProblemError::Variant {
            location: location.clone(),
            variant: row.name.clone(),
            field: key.clone(),
            message,
        })?;
        overrides.push(Override {
            key,
            value: shown,
            location,
        });
    }
    // The base's description names the base's curve and speed: the variant's says what
    // the row changed, unless the row sets its own.
    if !overrides.iter().any(|o| o.key == "description") {
        let base_description = doc
            .get("description")
            .and_then(Value::as_str)
            .unwrap_or(base_name)
            .to_string();
        doc.insert(
            "description".into(),
            Value::String(format!(
                "{base_description}; study variant `{}`: {}",
                row.name,
                changes(&overrides)
            )),
        );
    }
    for key in DATA_FILE_KEYS {
        if let Some(Value::String(file)) = overrides::value_at(&doc, key) {
            let file = Path::new(file);
            if file.is_relative() {
                let absolute = std::path::absolute(base_dir.join(file))
                    .unwrap_or_else(|_| base_dir.join(file));
                let text = Value::String(absolute.to_string_lossy().into_owned());
                // The key is there: setting it again cannot fail.
                let _ = overrides::set(&mut doc, key, text);
            }
        }
    }
    let body = toml::to_string(&doc).map_err(|e| ProblemError::Variant {
        location: row.origin.clone(),
        variant: row.name.clone(),
        field: "(top level)".into(),
        message: format!("cannot be written as TOML: {e}"),
    })?;
    let text = format!(
        "# Variant `{}` of a dither-opt study: the base problem `{base_name}` with {}.\n\
         # Generated by `dither-opt study`; edit the study file, not this one.\n\n{body}",
        row.name,
        changes(&overrides)
    );
    let name = PathBuf::from(format!("{} [variant {}]", study.name.display(), row.name));
    let in_row = |err: ProblemError| locate_in_row(err, &row.name, &name, &row.origin, &overrides);
    let loaded = LoadedProblem::from_source(SourceText::new(&name, text), base_dir.to_path_buf())
        .map_err(&in_row)?;
    loaded.data_files().map_err(&in_row)?;
    Ok(Variant {
        name: row.name,
        origin: row.origin,
        overrides,
        text: loaded.source.text,
        hash: loaded.hash,
    })
}

/// The values a row sets, as its variant's file and description quote them.
fn changes(overrides: &[Override]) -> String {
    if overrides.is_empty() {
        return "nothing changed".to_string();
    }
    overrides
        .iter()
        .map(|o| format!("{} = {}", o.key, o.value))
        .collect::<Vec<_>>()
        .join(", ")
}

/// An error of the loader in a variant's generated file, located at the study row: at the
/// key the row sets where the error is about it (or inside it), at the row otherwise. An
/// error in a data file keeps its location there.
fn locate_in_row(
    err: ProblemError,
    variant: &str,
    generated: &Path,
    origin: &Location,
    overrides: &[Override],
) -> ProblemError {
    let (location, field, message) = match err {
        ProblemError::Syntax {
            location,
            field,
            message,
        } => (location, field, message),
        ProblemError::Invalid {
            location,
            field,
            expected,
            found,
        } => (
            location,
            field,
            format!("expected {expected}, found {found}"),
        ),
        other => return other,
    };
    if location.file != generated {
        return ProblemError::Variant {
            location,
            variant: variant.to_string(),
            field,
            message,
        };
    }
    let within = |key: &str| {
        field == key
            || field
                .strip_prefix(key)
                .is_some_and(|rest| rest.starts_with(['.', '[']))
    };
    match overrides
        .iter()
        .filter(|o| within(&o.key))
        .max_by_key(|o| o.key.len())
    {
        Some(o) => ProblemError::Variant {
            location: o.location.clone(),
            variant: variant.to_string(),
            field,
            message,
        },
        None => ProblemError::Variant {
            location: origin.clone(),
            variant: variant.to_string(),
            field,
            message: format!("{message} (a value of the base problem, with this row's changes)"),
        },
    }
}
