//! The report's content as data: headings, paragraphs and tables, rendered to Markdown (the `.md`
//! files) and to HTML (`report.html`) from the same blocks, so neither is parsed back from the
//! other and a `|` in a cell cannot break a table.
use std::fmt::Write as _;

#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// Level 1 = the section's own title.
    Heading(u8, String),
    Paragraph(String),
    Table(Table),
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(header: &[&str]) -> Self {
        Table {
            header: header.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// A table whose header is written as in Markdown: `"solver | scenes | mean"`.
    pub fn with_columns(header: &str) -> Self {
        Table {
            header: header.split(" | ").map(|h| h.trim().to_string()).collect(),
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }

    /// The table with a row appended per item, `cells` giving an item's cells in column order.
    pub fn with_rows<T>(
        mut self,
        items: impl IntoIterator<Item = T>,
        cells: impl FnMut(T) -> Vec<String>,
    ) -> Self {
        self.rows.extend(items.into_iter().map(cells));
        self
    }
}

fn markdown_cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

fn markdown_row(cells: &[String]) -> String {
    let cells: Vec<String> = cells.iter().map(|c| markdown_cell(c)).collect();
    format!("| {} |\n", cells.join(" | "))
}

/// Blocks separated by one blank line; tables as pipe tables.
pub fn to_markdown(blocks: &[Block]) -> String {
    let mut s = String::new();
    for (i, b) in blocks.iter().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        match b {
            Block::Heading(level, text) => {
                let _ = writeln!(s, "{} {text}", "#".repeat(usize::from(*level).max(1)));
            }
            Block::Paragraph(text) => {
                let _ = writeln!(s, "{text}");
            }
            Block::Table(t) => {
                s.push_str(&markdown_row(&t.header));
                let _ = writeln!(s, "|{}", "---|".repeat(t.header.len()));
                for r in &t.rows {
                    s.push_str(&markdown_row(r));
                }
            }
        }
    }
    s
}

pub fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A section of `report.html`: its title is the blocks' leading level-1 heading if they have one,
/// else `title`; deeper headings nest below it.
pub fn section_html(title: &str, blocks: &[Block]) -> String {
    let mut html = String::new();
    let (title, body) = match blocks.first() {
        Some(Block::Heading(1, t)) => (t.as_str(), &blocks[1..]),
        _ => (title, blocks),
    };
    let _ = writeln!(html, "<h2>{}</h2>", escape_html(title));
    for b in body {
        match b {
            Block::Heading(level, text) => {
                let h = (usize::from(*level) + 1).clamp(3, 6);
                let _ = writeln!(html, "<h{h}>{}</h{h}>", escape_html(text));
            }
            Block::Paragraph(text) => {
                let _ = writeln!(html, "<p>{}</p>", escape_html(text));
            }
            Block::Table(t) => {
                html.push_str("<div class=\"table\"><table>\n<thead><tr>");
                for h in &t.header {
                    let _ = write!(html, "<th>{}</th>", escape_html(h));
                }
                html.push_str("</tr></thead>\n<tbody>\n");
                for r in &t.rows {
                    html.push_str("<tr>");
                    for c in r {
                        let _ = write!(html, "<td>{}</td>", escape_html(c));
                    }
                    html.push_str("</tr>\n");
                }
                html.push_str("</tbody></table></div>\n");
            }
        }
    }
    html
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<Block> {
        let mut t = Table::new(&["solver", "value"]);
        t.push(vec!["a|b".into(), "<1>".into()]);
        vec![
            Block::Heading(1, "Title".into()),
            Block::Paragraph("Intro.".into()),
            Block::Heading(2, "Part".into()),
            Block::Table(t),
        ]
    }

    #[test]
    fn markdown_separates_blocks_and_escapes_pipes() {
        assert_eq!(
            to_markdown(&sample()),
            "# Title\n\nIntro.\n\n## Part\n\n| solver | value |\n|---|---|\n| a\\|b | <1> |\n"
        );
    }

    #[test]
    fn html_uses_real_headings_and_escapes_cells() {
        let html = section_html("ignored", &sample());
        assert!(
            html.starts_with("<h2>Title</h2>\n<p>Intro.</p>\n<h3>Part</h3>"),
            "{html}"
        );
        assert!(html.contains("<th>solver</th>"));
        assert!(html.contains("<td>a|b</td><td>&lt;1&gt;</td>"), "{html}");
        assert!(!html.contains('#'));
        let untitled = section_html("Leaderboard", &sample()[1..]);
        assert!(untitled.starts_with("<h2>Leaderboard</h2>"));
    }
}
