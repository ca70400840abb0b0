//! The variant table of a study: a CSV file, one row per curve, vehicle or condition. The
//! header names the columns: `name` first, then the key paths of the problem file that the
//! rows set. An empty cell keeps the base problem's value; `#` starts a comment line.

use super::super::{Location, SourceText};

/// One cell of a row: the text and where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// The text, trimmed.
    pub text: String,
    /// The 1-based column of its first character.
    pub column: usize,
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The 1-based line.
    pub line: usize,
    /// The variant's name (the first cell).
    pub name: Cell,
    /// The key path and cell of every column after the first (empty cells left out).
    pub cells: Vec<(String, Cell)>,
}

/// A table that is not one: the line, column and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct TableError {
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What was expected.
    pub message: String,
}

impl TableError {
    /// The error located in the table's file.
    pub fn location(&self, source: &SourceText) -> Location {
        source.location_at(self.line, Some(self.column))
    }
}

/// Splits a line into cells at commas, each trimmed, with its 1-based column.
fn cells(text: &str) -> Vec<Cell> {
    super::super::modal_file::fields(text)
        .into_iter()
        .map(|(column, text)| Cell {
            text: text.to_string(),
            column,
        })
        .collect()
}

/// Reads the table: the header (`name`, then key paths accepted by `is_key_path`), then
/// the rows, each with as many cells as the header.
pub fn parse(text: &str, is_key_path: impl Fn(&str) -> bool) -> Result<Vec<Row>, TableError> {
    let err = |line: usize, column: usize, message: String| TableError {
        line,
        column,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(err(
            1,
            1,
            "expected a header line `name,<key path>,...`, found an empty table".into(),
        ));
    };
    let header = cells(header);
    if header[0].text != "name" {
        return Err(err(
            header_line,
            header[0].column,
            format!(
                "expected `name` as the first column, found `{}`",
                header[0].text
            ),
        ));
    }
    for (i, h) in header.iter().enumerate().skip(1) {
        if !is_key_path(&h.text) {
            return Err(err(
                header_line,
                h.column,
                format!(
                    "expected a key path of the problem file (`operating.speed_kmh`), found `{}`",
                    h.text
                ),
            ));
        }
        if let Some(first) = header[1..i].iter().find(|o| o.text == h.text) {
            return Err(err(
                header_line,
                h.column,
                format!(
                    "expected each key path once, found `{}` again (column {})",
                    h.text, first.column
                ),
            ));
        }
    }
    let mut rows = Vec::new();
    for (line, text) in lines {
        let row = cells(text);
        if row.len() != header.len() {
            let column = row.last().map_or(1, |c| c.column);
            return Err(err(
                line,
                column,
                format!(
                    "expected {} cells as in the header, found {}",
                    header.len(),
                    row.len()
                ),
            ));
        }
        let mut row = row.into_iter();
        let name = row.next().unwrap_or(Cell {
            text: String::new(),
            column: 1,
        });
        let cells = header[1..]
            .iter()
            .zip(row)
            .filter(|(_, c)| !c.text.is_empty())
            .map(|(h, c)| (h.text.clone(), c))
            .collect();
        rows.push(Row { line, name, cells });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn any(_: &str) -> bool {
        true
    }

    #[test]
    fn rows_keep_their_lines_and_columns() {
        let text = "# curves\nname, operating.speed_kmh ,operating.curve.radius\n\nr150,60,150\nr300,,300\n";
        let rows = parse(text, any).expect("parses");
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].line, 4);
        assert_eq!(rows[0].cells[1].0, "operating.curve.radius");
        assert_eq!(rows[0].cells[1].1.column, 9);
        // The empty cell keeps the base value: no override.
        assert_eq!(rows[1].cells.len(), 1);
    }

    #[test]
    fn a_bad_header_or_row_is_located() {
        let e = parse("id,a\nx,1\n", any).expect_err("no name");
        assert_eq!((e.line, e.column), (1, 1));
        let e = parse("name,a,a\n", any).expect_err("twice");
        assert_eq!((e.line, e.column), (1, 8));
        let e = parse("name,a\nx,1,2\n", any).expect_err("three cells");
        assert_eq!(e.line, 2);
        let e = parse("name,a b\n", |k: &str| !k.contains(' ')).expect_err("not a key path");
        assert_eq!(e.column, 6);
    }
}
