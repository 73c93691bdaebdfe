//! Fitting text to a width: wrapping with a hanging indent, or cutting with `…`.
//!
//! Every line the app draws goes through here, so no line is ever cut mid-word without an
//! ellipsis: a line that does not fit wraps at a space, its continuation rows indented two
//! columns deeper than the line's own indent; a word wider than a whole row is cut with `…`
//! and continues on the next row. Each row remembers which part of which logical line it
//! shows ([`Row`]), so tests can check that nothing was lost.

use ratatui::style::Style;
use ratatui::text::{Line, Span};

/// The mark of text cut short.
pub const ELLIPSIS: char = '…';

/// Extra indent of a wrapped line's continuation rows, columns.
pub const HANG: usize = 2;

/// Display width of a character (0, 1 or 2 columns).
#[must_use]
pub fn char_width(c: char) -> usize {
    let mut tmp = [0_u8; 4];
    Span::raw(&*c.encode_utf8(&mut tmp)).width()
}

/// Display width of a string.
#[must_use]
pub fn str_width(s: &str) -> usize {
    Span::raw(s).width()
}

/// One screen row of wrapped text.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// What the row draws (indent included).
    pub line: Line<'static>,
    /// Which logical line it comes from.
    pub source: usize,
    /// The characters of that line it shows, `start..end` (character offsets).
    pub start: usize,
    /// End of the shown characters (exclusive).
    pub end: usize,
    /// Whether the row ends in `…` because a word was cut.
    pub cut: bool,
}

impl Row {
    /// The row's text.
    #[must_use]
    pub fn text(&self) -> String {
        self.line.spans.iter().map(|s| s.content.as_ref()).collect()
    }
}

/// The characters of a line with their styles (line style patched by span style).
fn styled_chars(line: &Line<'_>) -> Vec<(char, Style)> {
    let mut out = Vec::new();
    for span in &line.spans {
        let style = line.style.patch(span.style);
        out.extend(span.content.chars().map(|c| (c, style)));
    }
    out
}

/// The plain text of a line.
#[must_use]
pub fn line_text(line: &Line<'_>) -> String {
    line.spans.iter().map(|s| s.content.as_ref()).collect()
}

/// Builds a line from styled characters, merging runs of one style.
fn build(prefix: usize, chars: &[(char, Style)], ellipsis: Option<Style>) -> Line<'static> {
    let mut spans: Vec<Span<'static>> = Vec::new();
    if prefix > 0 {
        spans.push(Span::raw(" ".repeat(prefix)));
    }
    let mut run = String::new();
    let mut run_style: Option<Style> = None;
    for &(c, style) in chars {
        if run_style != Some(style) {
            if let Some(s) = run_style
                && !run.is_empty()
            {
                spans.push(Span::styled(std::mem::take(&mut run), s));
            }
            run_style = Some(style);
        }
        run.push(c);
    }
    if let Some(s) = run_style
        && !run.is_empty()
    {
        spans.push(Span::styled(run, s));
    }
    if let Some(style) = ellipsis {
        spans.push(Span::styled(ELLIPSIS.to_string(), style));
    }
    Line::from(spans)
}

/// Wraps logical lines to `width` columns: breaks at spaces, continuation rows indented
/// [`HANG`] columns deeper than the line's leading spaces, over-long words cut with `…`.
#[must_use]
pub fn wrap(lines: &[Line<'_>], width: usize) -> Vec<Row> {
    wrap_hanging(lines, width, None)
}

/// [`wrap`] with continuation rows indented `hang` columns (None: the line's indent plus
/// [`HANG`]), for tables whose text column starts further in.
#[must_use]
pub fn wrap_hanging(lines: &[Line<'_>], width: usize, hang: Option<usize>) -> Vec<Row> {
    let mut rows = Vec::new();
    for (source, line) in lines.iter().enumerate() {
        wrap_one(line, source, width, hang, &mut rows);
    }
    rows
}

fn wrap_one(
    line: &Line<'_>,
    source: usize,
    width: usize,
    hang: Option<usize>,
    rows: &mut Vec<Row>,
) {
    let chars = styled_chars(line);
    let n = chars.len();
    let widths: Vec<usize> = chars.iter().map(|(c, _)| char_width(*c)).collect();
    if width == 0 {
        return;
    }
    let total: usize = widths.iter().sum();
    if total <= width {
        rows.push(Row {
            line: build(0, &chars, None),
            source,
            start: 0,
            end: n,
            cut: false,
        });
        return;
    }
    let indent = chars.iter().take_while(|(c, _)| *c == ' ').count();
    let hang = hang.unwrap_or(indent + HANG).min(width / 2);
    let mut pos = 0;
    let mut first = true;
    while pos < n {
        if !first {
            while pos < n && chars[pos].0 == ' ' {
                pos += 1;
            }
            if pos == n {
                break;
            }
        }
        let prefix = if first { 0 } else { hang };
        let avail = width.saturating_sub(prefix).max(1);
        let mut w = 0;
        let mut end = pos;
        while end < n && w + widths[end] <= avail {
            w += widths[end];
            end += 1;
        }
        if end == n {
            rows.push(Row {
                line: build(prefix, &chars[pos..n], None),
                source,
                start: pos,
                end: n,
                cut: false,
            });
            break;
        }
        // The first column a break may happen after: never inside the line's own indent.
        let floor = if first { indent.max(pos) } else { pos };
        let break_at = if chars[end].0 == ' ' && end > floor {
            Some(end)
        } else {
            (floor + 1..end).rev().find(|&k| chars[k].0 == ' ')
        };
        if let Some(k) = break_at {
            let mut stop = k;
            while stop > pos && chars[stop - 1].0 == ' ' {
                stop -= 1;
            }
            rows.push(Row {
                line: build(prefix, &chars[pos..stop], None),
                source,
                start: pos,
                end: stop,
                cut: false,
            });
            pos = k;
        } else {
            // One word wider than the row: cut it with an ellipsis, go on with the rest.
            let mut w = 0;
            let mut stop = pos;
            while stop < n && w + widths[stop] < avail {
                w += widths[stop];
                stop += 1;
            }
            if stop == pos {
                stop = pos + 1;
            }
            let style = chars[stop - 1].1;
            rows.push(Row {
                line: build(prefix, &chars[pos..stop], Some(style)),
                source,
                start: pos,
                end: stop,
                cut: true,
            });
            pos = stop;
        }
        first = false;
    }
}

/// The line cut to `width` columns, ending in `…` when it did not fit.
#[must_use]
pub fn truncate(line: &Line<'_>, width: usize) -> Line<'static> {
    let chars = styled_chars(line);
    let total: usize = chars.iter().map(|(c, _)| char_width(*c)).sum();
    if total <= width {
        return build(0, &chars, None);
    }
    if width == 0 {
        return Line::default();
    }
    let mut w = 0;
    let mut stop = 0;
    while stop < chars.len() && w + char_width(chars[stop].0) < width {
        w += char_width(chars[stop].0);
        stop += 1;
    }
    // Cut after a whole word where one ends close to the edge, so the ellipsis reads well.
    let style = chars
        .get(stop.saturating_sub(1))
        .map_or(Style::default(), |c| c.1);
    let mut kept = &chars[..stop];
    while kept.last().is_some_and(|(c, _)| *c == ' ') {
        kept = &kept[..kept.len() - 1];
    }
    build(0, kept, Some(style))
}

/// A string cut to `width` columns, ending in `…` when it did not fit.
#[must_use]
pub fn fit_str(s: &str, width: usize) -> String {
    line_text(&truncate(&Line::from(s), width))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(rows: &[Row]) -> Vec<String> {
        rows.iter().map(Row::text).collect()
    }

    #[test]
    fn wraps_at_spaces_with_a_hanging_indent() {
        let rows = wrap(&[Line::from(" the quick brown fox jumps over")], 12);
        assert_eq!(
            texts(&rows),
            vec![" the quick", "   brown fox", "   jumps", "   over"]
        );
        assert!(rows.iter().all(|r| !r.cut));
    }

    #[test]
    fn cuts_a_long_word_with_an_ellipsis_and_keeps_the_rest() {
        let rows = wrap(&[Line::from("abcdefghijkl")], 5);
        assert_eq!(
            texts(&rows),
            vec!["abcd…", "  ef…", "  gh…", "  ij…", "  kl"]
        );
    }

    #[test]
    fn a_line_that_fits_is_one_row() {
        let rows = wrap(&[Line::from("fits"), Line::from("")], 10);
        assert_eq!(texts(&rows), vec!["fits", ""]);
        assert_eq!(rows[1].source, 1);
    }

    #[test]
    fn truncation_ends_in_an_ellipsis() {
        assert_eq!(
            fit_str("delay 2 applied: the avoiding motion", 20),
            "delay 2 applied: th…"
        );
        assert_eq!(fit_str("short", 20), "short");
        assert_eq!(fit_str("ab cd", 4), "ab…");
    }
}
