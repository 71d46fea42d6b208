//! The results as GitHub-flavoured Markdown, for a pull-request comment: per file a heading,
//! the options, the channel table (the terminal's columns, names whole), the animation
//! table and the summary.

use super::super::{FileInspection, InspectOptions};
use super::cells::{cells, show_reduce, shown, Role, COLUMNS};
use super::{
    clip_cells, clip_figure, counts, options_shown, show_seams, verdict_lines, worst_line,
    CLIP_HEADERS,
};

/// A cell's text made safe inside a Markdown table: `|` escaped, line breaks as spaces.
pub fn cell(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('|', "\\|")
        .replace(['\n', '\r'], " ")
}

fn table(header: &[String], right: &[bool], rows: &[Vec<String>]) -> String {
    let mut out = format!(
        "| {} |\n|{}|\n",
        header
            .iter()
            .map(|h| cell(h))
            .collect::<Vec<_>>()
            .join(" | "),
        right
            .iter()
            .map(|&r| if r { "---:" } else { "---" })
            .collect::<Vec<_>>()
            .join("|")
    );
    for r in rows {
        out.push_str(&format!(
            "| {} |\n",
            r.iter().map(|c| cell(c)).collect::<Vec<_>>().join(" | ")
        ));
    }
    out
}

/// One file as Markdown.
pub fn file_md(f: &FileInspection, opts: &InspectOptions) -> String {
    let cols = shown(show_seams(f, opts), show_reduce(&f.channels));
    let header: Vec<String> = cols
        .iter()
        .filter_map(|&c| COLUMNS.get(c).map(|col| col.header.to_string()))
        .collect();
    let right: Vec<bool> = cols
        .iter()
        .map(|&c| {
            COLUMNS
                .get(c)
                .is_some_and(|col| col.role == Role::Figure && col.header != "UNIT")
        })
        .collect();
    let rows: Vec<Vec<String>> = f
        .channels
        .iter()
        .map(|r| {
            let all = cells(r);
            cols.iter()
                .map(|&c| all.get(c).cloned().unwrap_or_default())
                .collect()
        })
        .collect();
    let options: Vec<String> = options_shown(opts)
        .into_iter()
        .map(|(k, v)| format!("{k} `{v}`"))
        .collect();
    let mut out = format!(
        "### {}\n\n{}; {}\n\n",
        cell(&f.file.display().to_string()),
        counts(f),
        options.join(", ")
    );
    out.push_str(&table(&header, &right, &rows));
    if !f.clips.is_empty() {
        let header: Vec<String> = CLIP_HEADERS.iter().map(|s| s.to_string()).collect();
        let right: Vec<bool> = (0..CLIP_HEADERS.len()).map(clip_figure).collect();
        let rows: Vec<Vec<String>> = f.clips.iter().map(clip_cells).collect();
        out.push('\n');
        out.push_str(&table(&header, &right, &rows));
    }
    out.push_str(&format!(
        "\n**Summary:** {}\n\n**Checked:**\n\n",
        cell(&worst_line(f))
    ));
    for line in verdict_lines(&f.channels, opts) {
        out.push_str(&format!("- {}\n", cell(&line)));
    }
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pipes_are_escaped() {
        assert_eq!(cell("a|b"), "a\\|b");
    }
}
