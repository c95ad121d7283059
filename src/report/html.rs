//! `report.html`: one self-contained page per results directory (inline
//! CSS, no scripts, no network), showing tables and the SVG plots written
//! beside it, readable offline in a browser.

use std::fmt::Write;

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A table from a header and rows of cells (escaped here).
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = String::from("<table>\n<tr>");
    for h in header {
        let _ = write!(s, "<th>{}</th>", esc(h));
    }
    s.push_str("</tr>\n");
    for r in rows {
        s.push_str("<tr>");
        for c in r {
            let _ = write!(s, "<td>{}</td>", esc(c));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table>\n");
    s
}

/// A page: title, sections (heading, HTML body) and the plot files to show.
pub fn page(title: &str, sections: &[(String, String)], plots: &[String]) -> Vec<u8> {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n<style>\nbody {{ font-family: sans-serif; margin: 2em; max-width: 1100px; }}\ntable {{ border-collapse: collapse; margin: 0.5em 0 1.5em; }}\nth, td {{ border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: right; }}\nth {{ background: #eee; }}\ntd:first-child {{ text-align: left; }}\nimg {{ max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; }}\npre {{ background: #f6f6f6; padding: 0.8em; }}\n</style>\n</head>\n<body>\n<h1>{t}</h1>\n<p>hpopt report. Units: mm, N, degrees; travel positive in bump, camber positive top-out, toe positive toe-in.</p>\n",
        t = esc(title)
    );
    for (h, body) in sections {
        let _ = write!(s, "<h2>{}</h2>\n{}\n", esc(h), body);
    }
    if !plots.is_empty() {
        s.push_str("<h2>Plots</h2>\n");
        for p in plots {
            let _ = writeln!(s, "<p><img src=\"{0}\" alt=\"{0}\"></p>", esc(p));
        }
    }
    s.push_str("</body>\n</html>\n");
    s.into_bytes()
}
