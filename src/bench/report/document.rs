//! The report's content as data: headings, paragraphs and tables, rendered to Markdown (the `.md`
//! files) and to HTML (`report.html`) from the same blocks, so neither is parsed back from the
//! other and a `|` in a cell cannot break a table. In HTML every table sorts by a click on a
//! column header, long ones fold away, figures sit beside each other next to their numbers.
use crate::error::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// Level 1 = the section's own title.
    Heading(u8, String),
    Paragraph(String),
    Table(Table),
    /// An SVG file of the results folder (path relative to it), inlined in HTML, linked in
    /// Markdown; consecutive figures share a row.
    Figure(Figure),
    /// Blocks a reader opens on demand (HTML `<details>`), under a one-line summary.
    Fold(String, Vec<Block>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub caption: String,
    pub file: String,
}

impl Block {
    pub fn figure(caption: impl Into<String>, file: impl Into<String>) -> Block {
        Block::Figure(Figure {
            caption: caption.into(),
            file: file.into(),
        })
    }
}

/// Tables longer than this fold away in HTML behind their row count.
pub const FOLDED_TABLE_ROWS: usize = 12;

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

/// Blocks separated by one blank line; tables as pipe tables, figures as image links, a fold as
/// its summary in bold above its blocks.
pub fn to_markdown(blocks: &[Block]) -> String {
    let mut s = String::new();
    for (i, b) in blocks.iter().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        match b {
            Block::Figure(f) => {
                let _ = writeln!(s, "![{}]({})", markdown_cell(&f.caption), f.file);
            }
            Block::Fold(summary, inner) => {
                let _ = writeln!(s, "**{summary}**\n\n{}", to_markdown(inner).trim_end());
            }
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
/// else `title`; deeper headings nest below it. Figures are read from `dir` and inlined.
pub fn section_html(title: &str, blocks: &[Block], dir: &Path) -> Result<String> {
    let (title, body) = match blocks.first() {
        Some(Block::Heading(1, t)) => (t.as_str(), &blocks[1..]),
        _ => (title, blocks),
    };
    let mut html = format!("<h2>{}</h2>\n", escape_html(title));
    html.push_str(&blocks_html(body, dir)?);
    Ok(html)
}

fn blocks_html(blocks: &[Block], dir: &Path) -> Result<String> {
    let mut html = String::new();
    let mut i = 0;
    while i < blocks.len() {
        match &blocks[i] {
            Block::Heading(level, text) => {
                let h = (usize::from(*level) + 1).clamp(3, 6);
                let _ = writeln!(html, "<h{h}>{}</h{h}>", escape_html(text));
            }
            Block::Paragraph(text) => {
                let _ = writeln!(html, "<p>{}</p>", escape_html(text));
            }
            Block::Table(t) => html.push_str(&table_html(t)),
            Block::Fold(summary, inner) => {
                let _ = writeln!(
                    html,
                    "<details class=\"fold\"><summary>{}</summary>\n{}</details>",
                    escape_html(summary),
                    blocks_html(inner, dir)?
                );
            }
            Block::Figure(_) => {
                html.push_str("<div class=\"figures\">\n");
                while let Some(Block::Figure(f)) = blocks.get(i) {
                    html.push_str(&figure_html(f, dir)?);
                    i += 1;
                }
                html.push_str("</div>\n");
                continue;
            }
        }
        i += 1;
    }
    Ok(html)
}

/// A sortable table; one longer than [`FOLDED_TABLE_ROWS`] folds behind its row count.
fn table_html(t: &Table) -> String {
    let mut html = String::from("<div class=\"table\"><table class=\"sortable\">\n<thead><tr>");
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
    if t.rows.len() <= FOLDED_TABLE_ROWS {
        return html;
    }
    format!(
        "<details class=\"fold\"><summary>The full table: {} rows (click a column header to sort)</summary>\n{html}</details>\n",
        t.rows.len()
    )
}

fn figure_html(f: &Figure, dir: &Path) -> Result<String> {
    let path = dir.join(&f.file);
    let svg = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let body = svg.find("<svg").map(|i| &svg[i..]).unwrap_or(&svg);
    let wide = svg_attr(body, "width").is_some_and(|w| w >= WIDE_FIGURE_PX);
    Ok(format!(
        "<figure{}>{}<figcaption>{}</figcaption></figure>\n",
        if wide { " class=\"wide\"" } else { "" },
        responsive_svg(body),
        escape_html(&f.caption)
    ))
}

/// Figures at least this wide take a whole row of the figure grid instead of half of one.
const WIDE_FIGURE_PX: f64 = 1100.0;

/// A numeric attribute of an SVG's opening tag (`width="900"`, `height="400px"`).
fn svg_attr(svg: &str, name: &str) -> Option<f64> {
    let open = &svg[..svg.find('>')?];
    let key = format!(" {name}=\"");
    let start = open.find(&key)? + key.len();
    let len = open[start..].find('"')?;
    open[start..start + len].trim_end_matches("px").parse().ok()
}

/// Gives an inline SVG a viewBox from its width/height, so CSS can scale it to the page.
pub fn responsive_svg(svg: &str) -> String {
    let Some(end) = svg.find('>') else {
        return svg.to_string();
    };
    let open = &svg[..end];
    if open.contains("viewBox") {
        return svg.to_string();
    }
    match (svg_attr(svg, "width"), svg_attr(svg, "height")) {
        (Some(w), Some(h)) => format!("{open} viewBox=\"0 0 {w} {h}\"{}", &svg[end..]),
        _ => svg.to_string(),
    }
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
        let html = section_html("ignored", &sample(), Path::new(".")).unwrap();
        assert!(
            html.starts_with("<h2>Title</h2>\n<p>Intro.</p>\n<h3>Part</h3>"),
            "{html}"
        );
        assert!(html.contains("<th>solver</th>"));
        assert!(html.contains("<td>a|b</td><td>&lt;1&gt;</td>"), "{html}");
        assert!(!html.contains('#'));
        let untitled = section_html("Leaderboard", &sample()[1..], Path::new(".")).unwrap();
        assert!(untitled.starts_with("<h2>Leaderboard</h2>"));
    }

    #[test]
    fn long_tables_fold_and_every_table_sorts() {
        let mut t = Table::new(&["n"]);
        for i in 0..FOLDED_TABLE_ROWS {
            t.push(vec![i.to_string()]);
        }
        let short = table_html(&t);
        assert!(short.starts_with("<div class=\"table\"><table class=\"sortable\">"));
        t.push(vec!["last".into()]);
        let long = table_html(&t);
        assert!(long.starts_with("<details class=\"fold\"><summary>The full table: 13 rows"));
        assert!(long.trim_end().ends_with("</details>"), "{long}");
    }

    #[test]
    fn consecutive_figures_share_one_row_and_markdown_links_them() {
        let dir = std::env::temp_dir().join(format!("iknet-doc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("a.svg"),
            "<?xml?><svg width=\"10\" height=\"5\"></svg>",
        )
        .unwrap();
        let blocks = vec![
            Block::figure("A", "a.svg"),
            Block::figure("B", "a.svg"),
            Block::Paragraph("between".into()),
            Block::figure("C", "a.svg"),
        ];
        let html = blocks_html(&blocks, &dir).unwrap();
        assert_eq!(html.matches("<div class=\"figures\">").count(), 2, "{html}");
        assert_eq!(html.matches("<figure>").count(), 3);
        assert!(html.contains("<svg width=\"10\" height=\"5\" viewBox=\"0 0 10 5\">"));
        assert!(!html.contains("wide"), "a narrow figure takes half a row");
        std::fs::write(dir.join("w.svg"), "<svg width=\"1200\" height=\"5\"></svg>").unwrap();
        let wide = blocks_html(&[Block::figure("W", "w.svg")], &dir).unwrap();
        assert!(wide.contains("<figure class=\"wide\">"), "{wide}");
        assert!(!html.contains("<?xml"));
        assert!(to_markdown(&blocks).starts_with("![A](a.svg)\n\n![B](a.svg)\n"));
        let missing = blocks_html(&[Block::figure("X", "none.svg")], &dir).unwrap_err();
        assert!(missing.to_string().contains("none.svg"), "{missing}");
        let fold = vec![Block::Fold(
            "More".into(),
            vec![Block::Paragraph("x".into())],
        )];
        assert_eq!(to_markdown(&fold), "**More**\n\nx\n");
        assert!(blocks_html(&fold, &dir)
            .unwrap()
            .starts_with("<details class=\"fold\"><summary>More</summary>"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn svgs_get_a_view_box_so_they_scale() {
        let s = responsive_svg("<svg width=\"1600\" height=\"400\" xmlns=\"x\"><g/></svg>");
        assert!(
            s.starts_with(
                "<svg width=\"1600\" height=\"400\" xmlns=\"x\" viewBox=\"0 0 1600 400\">"
            ),
            "{s}"
        );
        let kept = "<svg viewBox=\"0 0 1 1\"></svg>";
        assert_eq!(responsive_svg(kept), kept);
    }
}
