//! `report.html`: one self-contained page per results folder (inline CSS,
//! no scripts, no network) showing tables and the SVG plots written beside
//! it, readable offline in a browser and without horizontal scrolling at
//! 1280 px.

use std::fmt::Write;

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A table from a header and rows of cells (escaped here). A cell starting
/// with `✔` or `✘` gets the class `ok` or `bad`.
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = String::from("<div class=\"scroll\"><table>\n<tr>");
    for h in header {
        let _ = write!(s, "<th>{}</th>", esc(h));
    }
    s.push_str("</tr>\n");
    for r in rows {
        s.push_str("<tr>");
        for c in r {
            let class = if c.starts_with('✔') {
                " class=\"ok\""
            } else if c.starts_with('✘') {
                " class=\"bad\""
            } else {
                ""
            };
            let _ = write!(s, "<td{class}>{}</td>", esc(c));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table></div>\n");
    s
}

/// A paragraph of escaped text.
#[cfg(feature = "plots")]
pub fn para(text: &str) -> String {
    format!("<p>{}</p>\n", esc(text))
}

/// A list of links to files beside the page.
#[cfg(feature = "plots")]
pub fn links(files: &[String]) -> String {
    let items: String = files
        .iter()
        .map(|f| format!("<li><a href=\"{0}\">{0}</a></li>", esc(f)))
        .collect();
    format!("<ul>{items}</ul>\n")
}

#[cfg(feature = "plots")]
/// A page: title, sections (heading, HTML body) and the plot files to show.
pub fn page(title: &str, sections: &[(String, String)], plots: &[String]) -> Vec<u8> {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{t}</title>\n<style>\nbody {{ font-family: sans-serif; margin: 1.5em auto; max-width: 1180px; padding: 0 1em; }}\n.scroll {{ overflow-x: auto; }}\ntable {{ border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.92em; }}\nth, td {{ border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }}\nth {{ background: #eee; }}\ntd:first-child {{ text-align: left; }}\ntd.ok {{ color: #186a1e; font-weight: bold; }}\ntd.bad {{ color: #b00020; font-weight: bold; }}\n.plots {{ display: flex; flex-wrap: wrap; gap: 0.5em; }}\n.plots img {{ width: 48%; min-width: 360px; border: 1px solid #ddd; }}\nimg {{ max-width: 100%; }}\npre {{ background: #f6f6f6; padding: 0.8em; overflow-x: auto; white-space: pre-wrap; }}\n</style>\n</head>\n<body>\n<h1>{t}</h1>\n<p>hpopt report. Units: mm, N, degrees; travel positive in bump, camber positive top-out, toe positive toe-in.</p>\n",
        t = esc(title)
    );
    for (h, body) in sections {
        let _ = write!(s, "<h2>{}</h2>\n{}\n", esc(h), body);
    }
    if !plots.is_empty() {
        s.push_str("<h2>Plots</h2>\n<div class=\"plots\">\n");
        for p in plots {
            let _ = writeln!(s, "<img src=\"{0}\" alt=\"{0}\">", esc(p));
        }
        s.push_str("</div>\n");
    }
    s.push_str("</body>\n</html>\n");
    s.into_bytes()
}
