//! The Markdown report: the same document as the HTML one, with figures referenced as the
//! SVG files written beside it (and a link to the PNG). Text is escaped for Markdown (HTML
//! special characters, table pipes, emphasis and link characters).

use super::document::{anchor, Block, Document};

/// Escape text for Markdown: HTML-escape `& < >`, backslash-escape characters with Markdown
/// meaning, and turn newlines into spaces (cells and list items are one line).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '|' | '\\' | '*' | '_' | '`' | '[' | ']' | '#' => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' => out.push(' '),
            _ => out.push(c),
        }
    }
    out
}

/// Render the document as Markdown; figure `name` is shown as `name.svg` with a link to
/// `name.png`.
pub fn render(doc: &Document) -> String {
    let mut o = String::with_capacity(16 * 1024);
    o.push_str(&format!("# {}\n\n", escape(&doc.title)));
    for block in &doc.blocks {
        match block {
            Block::Heading { level, text } => {
                let l = (*level).clamp(1, 4) as usize;
                o.push_str(&format!("{} {}\n\n", "#".repeat(l), escape(text)));
            }
            Block::Paragraph(text) => o.push_str(&format!("{}\n\n", escape(text))),
            Block::Table { headers, rows } => {
                let line = |cells: &[String]| {
                    let escaped: Vec<String> = cells.iter().map(|c| escape(c)).collect();
                    format!("| {} |\n", escaped.join(" | "))
                };
                o.push_str(&line(headers));
                o.push_str(&format!("|{}\n", " --- |".repeat(headers.len().max(1))));
                for row in rows {
                    o.push_str(&line(row));
                }
                o.push('\n');
            }
            Block::Figure { name, title } => {
                // File names come from `safe_file_stem`-like names: no escaping needed in the
                // link target, but the caption is text.
                o.push_str(&format!(
                    "![{}]({name}.svg)\n\n*{}* ([PNG]({name}.png))\n\n",
                    escape(title),
                    escape(title)
                ));
            }
            Block::Answer(text) => o.push_str(&format!("> **{}**\n\n", escape(text))),
            Block::Contents(headings) => {
                let links: Vec<String> = headings
                    .iter()
                    .map(|h| format!("[{}](#{})", escape(h), anchor(h)))
                    .collect();
                o.push_str(&format!("Contents: {}\n\n", links.join(" · ")));
            }
            Block::List(items) => {
                for item in items {
                    o.push_str(&format!("- {}\n", escape(item)));
                }
                o.push('\n');
            }
        }
    }
    o
}
