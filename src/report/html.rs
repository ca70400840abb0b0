//! The self-contained HTML report: one file, CSS inline, every plot inlined as SVG (no
//! external file, image or link). All text is HTML-escaped.

use super::document::{anchor, Block, Document};
use super::plots::Figure;

/// Escape text for HTML element content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

const STYLE: &str = "body{font-family:'DejaVu Sans',Verdana,sans-serif;max-width:1100px;\
margin:2em auto;padding:0 1em;color:#222;line-height:1.4}\
h1{border-bottom:2px solid #444}h2{border-bottom:1px solid #aaa;margin-top:2em}\
table{border-collapse:collapse;margin:0.8em 0}th,td{border:1px solid #bbb;padding:3px 8px;\
text-align:left;vertical-align:top}th{background:#eee}tr:nth-child(even) td{background:#fafafa}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto}figcaption{font-style:italic;color:#555}\
li{margin:0.2em 0}\
.answer{font-size:1.25em;font-weight:bold;background:#f3f6fa;border-left:6px solid #2b5d8a;\
padding:0.6em 0.9em}nav{margin:1em 0}";

/// Strip an XML declaration, if any, so the SVG can be inlined.
fn inline_svg(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

/// Render the document as a self-contained HTML page. Figures are looked up by name in
/// `figures`; a figure block without a rendered figure is shown as its caption only.
pub fn render(doc: &Document, figures: &[Figure]) -> String {
    let mut o = String::with_capacity(64 * 1024);
    o.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    o.push_str(&format!("<title>{}</title>\n", escape(&doc.title)));
    o.push_str(&format!("<style>{STYLE}</style>\n</head>\n<body>\n"));
    o.push_str(&format!("<h1>{}</h1>\n", escape(&doc.title)));
    for block in &doc.blocks {
        match block {
            Block::Heading { level, text } => {
                let l = (*level).clamp(1, 4);
                o.push_str(&format!(
                    "<h{l} id=\"{}\">{}</h{l}>\n",
                    escape(&anchor(text)),
                    escape(text)
                ));
            }
            Block::Paragraph(text) => o.push_str(&format!("<p>{}</p>\n", escape(text))),
            Block::Table { headers, rows } => {
                o.push_str("<table>\n<thead><tr>");
                for hd in headers {
                    o.push_str(&format!("<th>{}</th>", escape(hd)));
                }
                o.push_str("</tr></thead>\n<tbody>\n");
                for row in rows {
                    o.push_str("<tr>");
                    for cell in row {
                        o.push_str(&format!("<td>{}</td>", escape(cell)));
                    }
                    o.push_str("</tr>\n");
                }
                o.push_str("</tbody>\n</table>\n");
            }
            Block::Figure { name, title } => {
                o.push_str(&format!("<figure id=\"fig-{}\">\n", escape(name)));
                if let Some(f) = figures.iter().find(|f| &f.name == name) {
                    o.push_str(inline_svg(&f.svg));
                    o.push('\n');
                }
                o.push_str(&format!(
                    "<figcaption>{}</figcaption>\n</figure>\n",
                    escape(title)
                ));
            }
            Block::Answer(text) => {
                o.push_str(&format!("<p class=\"answer\">{}</p>\n", escape(text)));
            }
            Block::Contents(headings) => {
                o.push_str("<nav><p>Contents: ");
                let links: Vec<String> = headings
                    .iter()
                    .map(|h| format!("<a href=\"#{}\">{}</a>", escape(&anchor(h)), escape(h)))
                    .collect();
                o.push_str(&links.join(" · "));
                o.push_str("</p></nav>\n");
            }
            Block::List(items) => {
                o.push_str("<ul>\n");
                for item in items {
                    o.push_str(&format!("<li>{}</li>\n", escape(item)));
                }
                o.push_str("</ul>\n");
            }
        }
    }
    o.push_str("</body>\n</html>\n");
    o
}
