//! The text of a problem file (or a data file) with a map from key paths to positions, so that
//! errors found after parsing still name the line and column.

use std::ops::Range;
use std::path::{Path, PathBuf};

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::error::{Location, ProblemError};

/// A source text and the name it is reported under.
#[derive(Debug, Clone)]
pub struct SourceText {
    /// The name errors report (a path, or `<built-in paper-r220-freight>`).
    pub name: PathBuf,
    /// The whole text.
    pub text: String,
}

impl SourceText {
    /// Wraps a text under a name.
    pub fn new(name: impl AsRef<Path>, text: impl Into<String>) -> Self {
        Self {
            name: name.as_ref().to_path_buf(),
            text: text.into(),
        }
    }

    /// Reads a file into a source text. Bytes that are not UTF-8 are reported at the line and
    /// column of the first of them.
    pub fn read(path: &Path) -> Result<Self, ProblemError> {
        let bytes = std::fs::read(path).map_err(|source| ProblemError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        match String::from_utf8(bytes) {
            Ok(text) => Ok(Self::new(path, text)),
            Err(err) => Err(Self::not_utf8(path, err.as_bytes())),
        }
    }

    /// The error for bytes that are not UTF-8 text: the location of the first bad byte and,
    /// for a problem file, the key whose value holds it.
    fn not_utf8(path: &Path, bytes: &[u8]) -> ProblemError {
        let valid = match std::str::from_utf8(bytes) {
            Ok(_) => bytes.len(),
            Err(err) => err.valid_up_to(),
        };
        // The valid prefix locates the byte; the text read lossily names the key.
        let lossy = Self::new(path, String::from_utf8_lossy(bytes).into_owned());
        let field = SpanMap::build(&lossy.text)
            .path_at(valid)
            .unwrap_or("(top level)")
            .to_string();
        let bad = bytes.get(valid).copied().unwrap_or_default();
        ProblemError::Syntax {
            location: lossy.location(Some(valid)),
            field,
            message: format!("not UTF-8 text (byte 0x{bad:02x}); save the file as UTF-8"),
        }
    }

    /// The 1-based line and column of a byte offset.
    /// Columns count characters; an offset inside a character counts from its start.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |nl| nl + 1);
        let column = before[line_start..].chars().count() + 1;
        (line, column)
    }

    /// The location of a byte offset (or of the file alone).
    pub fn location(&self, offset: Option<usize>) -> Location {
        let (line, column) = match offset {
            Some(offset) => {
                let (l, c) = self.line_column(offset);
                (Some(clamp_u32(l)), Some(clamp_u32(c)))
            }
            None => (None, None),
        };
        Location {
            file: self.name.clone(),
            line,
            column,
        }
    }

    /// The location of a 1-based line and column, for line-oriented data files (CSV).
    pub fn location_at(&self, line: usize, column: Option<usize>) -> Location {
        Location {
            file: self.name.clone(),
            line: Some(clamp_u32(line)),
            column: column.map(clamp_u32),
        }
    }
}

fn clamp_u32(value: usize) -> u32 {
    u32::try_from(value).unwrap_or(u32::MAX)
}

/// Byte spans of every key path in a TOML document (`track.lateral.pad_stiffness`,
/// `actuators.stack[0].length`), built once per text.
#[derive(Debug, Default, Clone)]
pub struct SpanMap {
    /// Key path and span of each value.
    entries: Vec<(String, Range<usize>)>,
    /// Key path and span of each key as written (an unknown key's error points at it).
    keys: Vec<(String, Range<usize>)>,
}

impl SpanMap {
    /// Walks a TOML document; of a document that does not parse, the part the parser
    /// recovers (so that a syntax error names its key; the error is reported elsewhere).
    pub fn build(text: &str) -> Self {
        let mut map = SpanMap::default();
        let (doc, _errors) = DeTable::parse_recoverable(text);
        map.walk_table("", doc.get_ref());
        map
    }

    fn walk_table(&mut self, prefix: &str, table: &DeTable<'_>) {
        for (key, value) in table.iter() {
            let path = if prefix.is_empty() {
                key.get_ref().to_string()
            } else {
                format!("{prefix}.{}", key.get_ref())
            };
            self.keys.push((path.clone(), key.span()));
            self.walk_value(&path, value);
        }
    }

    fn walk_value(&mut self, path: &str, value: &Spanned<DeValue<'_>>) {
        self.entries.push((path.to_string(), value.span()));
        match value.get_ref() {
            DeValue::Table(table) => self.walk_table(path, table),
            DeValue::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    self.walk_value(&format!("{path}[{i}]"), item);
                }
            }
            _ => {}
        }
    }

    /// The span of a key path, or of its nearest parent that is present (a missing key is
    /// reported at the table that should hold it).
    pub fn span(&self, path: &str) -> Option<Range<usize>> {
        let mut candidate = path;
        loop {
            if let Some((_, span)) = self.entries.iter().find(|(p, _)| p == candidate) {
                return Some(span.clone());
            }
            let cut = candidate.rfind(['.', '['])?;
            candidate = &candidate[..cut];
        }
    }

    /// The innermost key path whose key or value contains a byte offset (for parser errors,
    /// which carry a span but not the path).
    pub fn path_at(&self, offset: usize) -> Option<&str> {
        self.keys
            .iter()
            .chain(&self.entries)
            .filter(|(_, span)| span.start <= offset && offset <= span.end)
            .min_by_key(|(_, span)| span.end - span.start)
            .map(|(path, _)| path.as_str())
    }

    /// The span of a key as written (for a key path that is in the text).
    pub fn key_span(&self, path: &str) -> Option<Range<usize>> {
        self.keys
            .iter()
            .find(|(p, _)| p == path)
            .map(|(_, span)| span.clone())
    }
}
