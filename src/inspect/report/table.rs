//! The terminal table of one file: a header line with the options, the channel rows (worst
//! first), a row per animation, and the summary that says what was checked.
//!
//! The table fits a width: when the natural table is wider, the names are shortened in the
//! middle (`b_Left…d_011`), the animation's first (down to 6 characters), the target's last
//! (down to 16: it is what tells rows apart), and FLAGS at its end down to 16; if that is not
//! enough, the least needed figures are hidden (SPACING first, then PEAK ACC and C2 JUMP,
//! TIME, INTERP, ...), which a footer line names; with none left to hide, the target goes
//! down to 10. Lines above and below the rows wrap at the width. Names are whole in the
//! other formats.

use super::super::FileInspection;
use super::super::InspectOptions;
use super::cells::{cells, show_reduce, shown, Role, COLUMNS};
use super::{
    clip_cells, clip_figure, counts, options_shown, show_seams, verdict_lines, worst_line,
    CLIP_HEADERS,
};

/// Narrowest a shortened ANIM gets.
const MIN_ANIM: usize = 6;
/// Narrowest a shortened TARGET gets while a figure column can still be hidden instead.
const MIN_TARGET: usize = 16;
/// Narrowest a shortened TARGET or PATH gets at all.
const MIN_NAME: usize = 10;
/// Narrowest the shortened flags get.
const MIN_FLAGS: usize = 16;

/// `s` in at most `width` characters, its middle replaced by `…` when it is longer.
pub fn shorten_middle(s: &str, width: usize) -> String {
    let n = s.chars().count();
    if n <= width || width == 0 {
        return s.to_string();
    }
    if width == 1 {
        return "…".into();
    }
    let keep = width - 1;
    let head = keep.div_ceil(2);
    let tail = keep - head;
    let mut out: String = s.chars().take(head).collect();
    out.push('…');
    out.extend(s.chars().skip(n - tail));
    out
}

/// `s` in at most `width` characters, its end replaced by `…` when it is longer.
pub fn shorten_end(s: &str, width: usize) -> String {
    let n = s.chars().count();
    if n <= width || width == 0 {
        return s.to_string();
    }
    let mut out: String = s.chars().take(width.saturating_sub(1)).collect();
    out.push('…');
    out
}

/// `text` wrapped at spaces into lines of at most `width` characters (0: one line), the
/// lines after the first indented by two spaces; a word longer than a line stands alone.
pub fn wrap(text: &str, width: usize) -> String {
    if width == 0 || chars(text) <= width {
        return format!("{text}\n");
    }
    let mut out = String::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let indent = if out.is_empty() { 0 } else { 2 };
        if !line.is_empty() && indent + chars(&line) + 1 + chars(word) > width {
            out.push_str(&" ".repeat(indent));
            out.push_str(&line);
            out.push('\n');
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        out.push_str(if out.is_empty() { "" } else { "  " });
        out.push_str(&line);
        out.push('\n');
    }
    out
}

fn chars(s: &str) -> usize {
    s.chars().count()
}

/// Lay out `rows` (the header first) in aligned columns separated by two spaces: figures
/// right-aligned, names and the last column left-aligned, trailing blanks trimmed.
pub fn align(rows: &[Vec<String>], figure: impl Fn(usize) -> bool) -> String {
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .map(|r| r.get(c).map_or(0, |s| chars(s)))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for r in rows {
        let mut line = String::new();
        for (c, cell) in r.iter().enumerate() {
            let w = widths.get(c).copied().unwrap_or(0);
            if c > 0 {
                line.push_str("  ");
            }
            let pad = w.saturating_sub(chars(cell));
            if figure(c) {
                line.push_str(&" ".repeat(pad));
                line.push_str(cell);
            } else {
                line.push_str(cell);
                if c + 1 < cols {
                    line.push_str(&" ".repeat(pad));
                }
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// The width of `rows` laid out by [`align`].
fn total_width(rows: &[Vec<String>]) -> usize {
    let cols = rows.iter().map(Vec::len).max().unwrap_or(0);
    let sum: usize = (0..cols)
        .map(|c| {
            rows.iter()
                .map(|r| r.get(c).map_or(0, |s| chars(s)))
                .max()
                .unwrap_or(0)
        })
        .sum();
    sum + 2 * cols.saturating_sub(1)
}

/// The channel rows of `f` (header first) fitted to `width` (0: no limit): the columns
/// shown (indexes into [`COLUMNS`]), the rows, and the headers of the hidden columns.
fn fitted(
    f: &FileInspection,
    seams: bool,
    width: usize,
) -> (Vec<usize>, Vec<Vec<String>>, Vec<&'static str>) {
    let all: Vec<Vec<String>> = f.channels.iter().map(cells).collect();
    let mut shown_cols = shown(seams, show_reduce(&f.channels));
    let build = |cols: &[usize], limits: &[usize]| -> Vec<Vec<String>> {
        let mut rows = vec![cols
            .iter()
            .filter_map(|&c| COLUMNS.get(c).map(|col| col.header.to_string()))
            .collect::<Vec<_>>()];
        for r in &all {
            rows.push(
                cols.iter()
                    .zip(limits)
                    .map(|(&c, &lim)| {
                        let cell = r.get(c).map_or("", String::as_str);
                        match COLUMNS.get(c).map(|col| col.role) {
                            Some(Role::Name) => shorten_middle(cell, lim),
                            Some(Role::Flags) => shorten_end(cell, lim),
                            _ => cell.to_string(),
                        }
                    })
                    .collect(),
            );
        }
        rows
    };
    let natural = |cols: &[usize]| -> Vec<usize> {
        cols.iter()
            .map(|&c| {
                let head = COLUMNS.get(c).map_or(0, |col| chars(col.header));
                all.iter()
                    .map(|r| r.get(c).map_or(0, |s| chars(s)))
                    .max()
                    .unwrap_or(0)
                    .max(head)
            })
            .collect()
    };
    // How far a column may be shortened: `last` when no figure column is left to hide.
    let floor = |c: usize, last: bool| {
        let col = COLUMNS.get(c);
        let head = col.map_or(0, |col| chars(col.header));
        match (col.map(|col| col.role), col.map(|col| col.header)) {
            (Some(Role::Name), Some("ANIM")) => MIN_ANIM.max(head),
            (Some(Role::Name), Some("TARGET")) if !last => MIN_TARGET,
            (Some(Role::Name), _) => MIN_NAME.max(head),
            (Some(Role::Flags), _) => MIN_FLAGS,
            _ => usize::MAX,
        }
    };
    // Shorten ANIM first, then the widest of the others, a character at a time, while the
    // rows are too wide and a column is above its floor.
    let shrink = |cols: &[usize], limits: &mut Vec<usize>, mut over: usize, last: bool| {
        while over > 0 {
            let above =
                |(i, &c): &(usize, &usize)| limits.get(*i).is_some_and(|&l| l > floor(c, last));
            let anim = cols
                .iter()
                .enumerate()
                .filter(above)
                .find(|(_, &c)| COLUMNS.get(c).is_some_and(|col| col.header == "ANIM"));
            let pick = anim.or_else(|| {
                cols.iter()
                    .enumerate()
                    .filter(above)
                    .max_by_key(|(i, _)| limits.get(*i).copied().unwrap_or(0))
            });
            let Some((i, _)) = pick else { break };
            if let Some(l) = limits.get_mut(i) {
                *l -= 1;
            }
            over -= 1;
        }
    };
    let mut hidden = Vec::new();
    loop {
        let mut limits = natural(&shown_cols);
        let rows = build(&shown_cols, &limits);
        if width == 0 || total_width(&rows) <= width {
            return (shown_cols, rows, hidden);
        }
        let last = !shown_cols
            .iter()
            .any(|&c| COLUMNS.get(c).is_some_and(|col| col.keep > 0));
        shrink(&shown_cols, &mut limits, total_width(&rows) - width, last);
        let rows = build(&shown_cols, &limits);
        if total_width(&rows) <= width {
            return (shown_cols, rows, hidden);
        }
        // Hide the least needed figure column left, if any.
        let victim = shown_cols
            .iter()
            .enumerate()
            .filter(|(_, &c)| COLUMNS.get(c).is_some_and(|col| col.keep > 0))
            .min_by_key(|(_, &c)| COLUMNS.get(c).map_or(u8::MAX, |col| col.keep))
            .map(|(i, _)| i);
        match victim {
            Some(i) => {
                let c = shown_cols.remove(i);
                if let Some(col) = COLUMNS.get(c) {
                    hidden.push(col.header);
                }
            }
            None => return (shown_cols, rows, hidden),
        }
    }
}

/// The row per animation: name, duration, channels, keys, whether it looks cyclic, and how
/// many of its channels are over their tolerance at `--fps`.
/// Fitted to `width` (0: no limit) by shortening the names in the middle, down to 10.
fn clip_rows(f: &FileInspection, width: usize) -> Vec<Vec<String>> {
    let mut rows: Vec<Vec<String>> = vec![CLIP_HEADERS.iter().map(|s| s.to_string()).collect()];
    rows.extend(f.clips.iter().map(clip_cells));
    let over = total_width(&rows).saturating_sub(width);
    if width > 0 && over > 0 {
        let name = rows
            .iter()
            .filter_map(|r| r.first().map(|s| chars(s)))
            .max()
            .unwrap_or(0);
        let limit = name.saturating_sub(over).max(MIN_NAME);
        for r in rows.iter_mut().skip(1) {
            if let Some(n) = r.first_mut() {
                *n = shorten_middle(n, limit);
            }
        }
    }
    rows
}

/// The table of one file fitted to `width` characters (0: no limit): a header line with
/// the options, the channel rows (worst first), the animation rows, the summary line, and
/// a footer pointing to the legend.
pub fn table(f: &FileInspection, opts: &InspectOptions, width: usize) -> String {
    let seams = show_seams(f, opts);
    let options: Vec<String> = options_shown(opts)
        .into_iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect();
    let mut out = wrap(
        &format!(
            "== {}: {} ({})",
            f.file.display(),
            counts(f),
            options.join(", "),
        ),
        width,
    );
    let (cols, rows, hidden) = fitted(f, seams, width);
    out.push_str(&align(&rows, |i| {
        cols.get(i)
            .and_then(|&c| COLUMNS.get(c))
            .is_some_and(|col| col.role == Role::Figure && col.header != "UNIT")
    }));
    if !f.clips.is_empty() {
        out.push('\n');
        out.push_str(&align(&clip_rows(f, width), clip_figure));
    }
    out.push_str(&wrap(&worst_line(f), width));
    for line in verdict_lines(&f.channels, opts) {
        out.push_str(&wrap(&line, width));
    }
    let mut footer =
        String::from("u: the row's UNIT; `inspect --explain` says what each column means");
    if !hidden.is_empty() {
        footer.push_str(&format!(
            "; hidden to fit {width} columns: {} (--width 0 shows all)",
            hidden.join(", ")
        ));
    }
    out.push_str(&wrap(&footer, width));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_shortened_in_the_middle() {
        assert_eq!(shorten_middle("b_LeftHand_011", 9), "b_Le…_011");
        assert_eq!(shorten_middle("short", 9), "short");
        assert_eq!(shorten_middle("abcdef", 1), "…");
        assert_eq!(shorten_end("sign-flips 3, kept", 8), "sign-fl…");
    }

    #[test]
    fn long_lines_wrap_at_spaces_with_an_indent() {
        assert_eq!(wrap("one two three four", 9), "one two\n  three\n  four\n");
        assert_eq!(wrap("one two three four", 0), "one two three four\n");
        assert_eq!(
            wrap("averyveryverylongword x", 5),
            "averyveryverylongword\n  x\n"
        );
        for line in wrap(&"word ".repeat(40), 30).lines() {
            assert!(line.chars().count() <= 30, "{line}");
        }
    }

    #[test]
    fn figures_align_right_and_names_left() {
        let rows = vec![
            vec!["NAME".to_string(), "N".to_string()],
            vec!["a".to_string(), "100".to_string()],
        ];
        assert_eq!(align(&rows, |c| c == 1), "NAME    N\na     100\n");
    }
}
