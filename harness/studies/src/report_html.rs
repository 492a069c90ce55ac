//! A Markdown report as one self-contained HTML page for a laptop screen: the tables as
//! tables, and each figure the report names ("Plot: `fig2_jitter.svg`.") drawn inline where it
//! is named, so the page can be mailed or opened offline without its directory.

use crate::error::{Error, Result};
use pulldown_cmark::{Options, Parser, html};
use std::path::Path;

/// The page's style: readable line length, tables that scroll rather than overflow, figures
/// scaled to the column.
const STYLE: &str = "body{font-family:sans-serif;max-width:72em;margin:1em auto;padding:0 1em;line-height:1.4}\
table{border-collapse:collapse;display:block;overflow-x:auto;margin:0.5em 0}\
td,th{border:1px solid #bbb;padding:2px 6px;text-align:left}th{background:#eee}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto}figcaption{color:#555;font-size:90%}";

/// The HTML page of `markdown`, with the SVG figures it names (files in `figures`) inline.
pub fn render(markdown: &str, title: &str, figures: &Path) -> Result<String> {
    let mut body = String::new();
    html::push_html(&mut body, Parser::new_ext(markdown, Options::ENABLE_TABLES));
    let mut page = String::with_capacity(body.len());
    let mut rest = body.as_str();
    // pulldown-cmark writes a named figure as <p>Plot: <code>name.svg</code>.</p>.
    while let Some(start) = rest.find("<p>Plot: <code>") {
        let after = &rest[start + "<p>Plot: <code>".len()..];
        let (Some(name_end), Some(p_end)) = (after.find("</code>"), after.find("</p>")) else { break };
        let name = &after[..name_end];
        let path = figures.join(name);
        let svg = std::fs::read_to_string(&path).map_err(Error::io(format!("the report names {}", path.display())))?;
        page.push_str(&rest[..start]);
        page.push_str(&format!("<figure>{svg}<figcaption>{name}</figcaption></figure>"));
        rest = &after[p_end + "</p>".len()..];
    }
    page.push_str(rest);
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{title}</title><style>{STYLE}</style></head><body>\n{page}</body></html>\n"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_figures_are_inlined_and_tables_rendered() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("f.svg"), "<svg width=\"10\" height=\"10\"><circle r=\"3\"/></svg>").unwrap();
        let md = "# T\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\nPlot: `f.svg`.\n\nafter\n";
        let page = render(md, "T", dir.path()).unwrap();
        assert!(page.contains("<table>") && page.contains("<td>2</td>"));
        assert!(page.contains("<figure><svg width=\"10\""), "{page}");
        assert!(!page.contains("Plot:") && page.contains("<p>after</p>"));
        assert!(render("Plot: `missing.svg`.\n", "T", dir.path()).is_err());
    }
}
