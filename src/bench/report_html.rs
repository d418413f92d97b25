//! A self-contained `report.html`: the leaderboard, the paper2d table, the correlation summary and
//! the SVG figures inlined (no external files or scripts).
use crate::error::Result;
use crate::util::atomic_file::write_bytes_atomically;
use std::path::Path;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Markdown pipe tables → HTML tables; other lines become paragraphs.
fn markdown_tables(md: &str) -> String {
    let mut html = String::new();
    let mut in_table = false;
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            if t.starts_with("|---") {
                continue;
            }
            if !in_table {
                html.push_str("<table>");
                in_table = true;
            }
            html.push_str("<tr>");
            for cell in t.trim_matches('|').split('|') {
                html.push_str(&format!("<td>{}</td>", escape(cell.trim())));
            }
            html.push_str("</tr>\n");
        } else {
            if in_table {
                html.push_str("</table>\n");
                in_table = false;
            }
            if !t.is_empty() {
                html.push_str(&format!("<p>{}</p>\n", escape(t)));
            }
        }
    }
    if in_table {
        html.push_str("</table>\n");
    }
    html
}

pub fn write_report(
    out: &Path,
    sections: &[(String, String)],
    figures: &[(String, std::path::PathBuf)],
) -> Result<()> {
    let mut html = String::from(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>iknet-bench report</title><style>body{font-family:sans-serif;margin:2em;max-width:1400px}table{border-collapse:collapse;font-size:12px}td{border:1px solid #ccc;padding:2px 6px}tr:first-child td{font-weight:bold;background:#eee}figure{display:inline-block;margin:1em;vertical-align:top}</style></head><body><h1>iknet-bench report</h1>\n",
    );
    for (title, md) in sections {
        html.push_str(&format!(
            "<h2>{}</h2>\n{}",
            escape(title),
            markdown_tables(md)
        ));
    }
    html.push_str("<h2>Figures</h2>\n");
    for (caption, path) in figures {
        if let Ok(svg) = std::fs::read_to_string(path) {
            let body = svg.find("<svg").map(|i| &svg[i..]).unwrap_or(&svg);
            html.push_str(&format!(
                "<figure>{body}<figcaption>{}</figcaption></figure>\n",
                escape(caption)
            ));
        }
    }
    html.push_str("</body></html>\n");
    write_bytes_atomically(&out.join("report.html"), html.as_bytes())
}
