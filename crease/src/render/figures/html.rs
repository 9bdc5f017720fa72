//! `report.html`: every figure with its title, picture (a relative link to its PNG), caption and
//! numbers. Self-contained (inline style, no scripts); all text is HTML-escaped.

use super::ReproduceReport;
use std::fmt::Write;

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Formats a number for the report: integers as such, others with 6 significant digits.
fn format_value(v: f64) -> String {
    if v.is_nan() {
        "—".to_string()
    } else if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        let digits = (5 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
        format!("{v:.digits$}")
    }
}

/// The HTML text of the report (see the module docs).
pub fn report_html(report: &ReproduceReport) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>crease: the paper's figures</title>\n<style>\n\
         body {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; }}\n\
         img {{ max-width: 100%; border: 1px solid #ddd; }}\n\
         table {{ border-collapse: collapse; margin: 0.5em 0 2em; }}\n\
         td {{ padding: 2px 12px; border-bottom: 1px solid #eee; }}\n\
         td.v {{ text-align: right; font-family: monospace; }}\n\
         </style>\n</head>\n<body>\n\
         <h1>The figures of Elsey &amp; Esedoglu (2009), regenerated</h1>\n\
         <p>Mode: {}. {} figures in {:.1} s. Energies are integrated curvatures in radians; mean \
         normal angles are means over faces, in degrees, to the clean surface.</p>\n",
        if report.quick {
            "quick (coarse meshes, few steps)"
        } else {
            "full"
        },
        report.figures.len(),
        report.seconds
    );
    for f in &report.figures {
        let _ = write!(
            h,
            "<section id=\"{id}\">\n<h2>{title}</h2>\n\
             <img src=\"{file}\" width=\"{w}\" height=\"{ht}\" alt=\"{title}\">\n\
             <p>{caption}</p>\n<table>\n",
            id = escape(&f.id),
            title = escape(&f.title),
            file = escape(&f.file),
            w = f.width,
            ht = f.height,
            caption = escape(&f.caption),
        );
        for n in &f.numbers {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td class=\"v\">{}</td><td>{}</td></tr>",
                escape(&n.name),
                format_value(n.value),
                escape(&n.unit)
            );
        }
        let _ = write!(
            h,
            "<tr><td>time for the figure</td><td class=\"v\">{:.2}</td><td>s</td></tr>\n\
             </table>\n</section>\n",
            f.seconds
        );
    }
    h.push_str("</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup() {
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }

    #[test]
    fn formats_values() {
        assert_eq!(format_value(3.0), "3");
        assert_eq!(format_value(12.566370614359172), "12.5664");
        assert_eq!(format_value(f64::NAN), "—");
    }
}
