//! The results as GitHub-flavoured Markdown, for a pull-request comment: per file a heading,
//! the options, the channel table (the terminal's columns, names whole), the animation
//! table and the summary.

use super::super::{FileInspection, InspectOptions};
use super::cells::{cells, shown, Role, COLUMNS};
use super::{num, options_shown, show_seams, summary_line};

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
    let cols = shown(show_seams(f, opts));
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
        "### {}\n\n{} {}, {} {}; {}\n\n",
        cell(&f.file.display().to_string()),
        f.animations,
        if f.animations == 1 {
            "animation"
        } else {
            "animations"
        },
        f.channels.len(),
        if f.channels.len() == 1 {
            "channel"
        } else {
            "channels"
        },
        options.join(", ")
    );
    out.push_str(&table(&header, &right, &rows));
    if !f.clips.is_empty() {
        let header: Vec<String> = [
            "ANIMATION",
            "DURATION s",
            "CHANNELS",
            "KEYS",
            "CYCLIC",
            "OVER TOL",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let rows: Vec<Vec<String>> = f
            .clips
            .iter()
            .map(|c| {
                vec![
                    c.label(),
                    num(c.duration()),
                    c.channels.to_string(),
                    c.keys.to_string(),
                    if c.cyclic { "yes" } else { "no" }.to_string(),
                    c.over_tolerance.to_string(),
                ]
            })
            .collect();
        out.push('\n');
        out.push_str(&table(
            &header,
            &[false, true, true, true, false, true],
            &rows,
        ));
    }
    let summary = summary_line(f, opts);
    let (worst, verdict) = summary.split_once('\n').unwrap_or((&summary, ""));
    out.push_str(&format!(
        "\n**Summary:** {}\n\n**Checked:** {}\n\n",
        cell(worst),
        cell(verdict)
    ));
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
