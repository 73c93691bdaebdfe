//! One line of text being typed: a value in the edit form, or a path to save to.
//!
//! It opens holding the old value, selected, as a selected field in a dialog does: the first
//! key typed replaces it, Backspace or Delete clears it, and a cursor key keeps it and moves the
//! cursor (Left to the start of the selection, Right to its end). Then: Left/Right move the
//! cursor a character, Home/End (and Ctrl-A/Ctrl-E) to the ends, Backspace/Delete remove the
//! character before/under the cursor, Ctrl-U deletes everything before the cursor (the whole
//! value where the cursor starts, at its end), Ctrl-K everything after it, and Ctrl-W the word
//! before it: back to a space or a `/`, so a path loses one folder or file name at a time.

use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Span;

/// A key that edits the line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineKey {
    /// One character left.
    Left,
    /// One character right.
    Right,
    /// To the start (Home, Ctrl-A).
    Home,
    /// To the end (End, Ctrl-E).
    End,
    /// Delete the character under the cursor (Delete).
    Delete,
    /// Delete everything before the cursor (Ctrl-U).
    ClearBefore,
    /// Delete everything from the cursor on (Ctrl-K).
    ClearAfter,
    /// Delete the word before the cursor (Ctrl-W).
    DeleteWord,
}

/// The longest line, in characters.
pub const MAX_CHARS: usize = 4096;

/// A line of text with a cursor, and whether the whole text is selected.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LineEdit {
    chars: Vec<char>,
    /// The cursor, a character index in `0..=len`.
    cursor: usize,
    /// The whole text is selected: typing replaces it.
    selected: bool,
}

impl LineEdit {
    /// An empty line.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// A line holding `text`, all of it selected, the cursor at its end.
    #[must_use]
    pub fn selected(text: &str) -> Self {
        let chars: Vec<char> = text.chars().take(MAX_CHARS).collect();
        Self {
            cursor: chars.len(),
            selected: !chars.is_empty(),
            chars,
        }
    }

    /// The text.
    #[must_use]
    pub fn text(&self) -> String {
        self.chars.iter().collect()
    }

    /// The cursor's character index.
    #[must_use]
    pub fn cursor(&self) -> usize {
        self.cursor
    }

    /// Whether the whole text is selected (the next character replaces it).
    #[must_use]
    pub fn is_selected(&self) -> bool {
        self.selected
    }

    /// The text before the cursor and from the cursor on.
    #[must_use]
    pub fn split(&self) -> (String, String) {
        let (a, b) = self.chars.split_at(self.cursor.min(self.chars.len()));
        (a.iter().collect(), b.iter().collect())
    }

    /// Types a character at the cursor (replacing the text when it is selected).
    pub fn insert(&mut self, c: char) {
        if self.selected {
            self.chars.clear();
            self.cursor = 0;
            self.selected = false;
        }
        if self.chars.len() < MAX_CHARS {
            self.chars.insert(self.cursor, c);
            self.cursor += 1;
        }
    }

    /// Backspace: deletes the character before the cursor (or the selected text).
    pub fn backspace(&mut self) {
        if self.take_selection() {
            return;
        }
        if self.cursor > 0 {
            self.cursor -= 1;
            self.chars.remove(self.cursor);
        }
    }

    /// Clears the selected text, if any; returns whether there was a selection.
    fn take_selection(&mut self) -> bool {
        if self.selected {
            self.chars.clear();
            self.cursor = 0;
            self.selected = false;
            true
        } else {
            false
        }
    }

    /// Applies an editing key.
    pub fn key(&mut self, key: LineKey) {
        let len = self.chars.len();
        match key {
            LineKey::Left if self.selected => self.cursor = 0,
            LineKey::Right if self.selected => self.cursor = len,
            LineKey::Left => self.cursor = self.cursor.saturating_sub(1),
            LineKey::Right => self.cursor = (self.cursor + 1).min(len),
            LineKey::Home => self.cursor = 0,
            LineKey::End => self.cursor = len,
            LineKey::Delete => {
                if !self.take_selection() && self.cursor < len {
                    self.chars.remove(self.cursor);
                }
            }
            LineKey::ClearBefore => {
                if !self.take_selection() {
                    self.chars.drain(..self.cursor);
                    self.cursor = 0;
                }
            }
            LineKey::ClearAfter => {
                if !self.take_selection() {
                    self.chars.truncate(self.cursor);
                }
            }
            LineKey::DeleteWord => {
                if !self.take_selection() {
                    let separator = |c: char| c.is_whitespace() || c == '/';
                    let mut start = self.cursor;
                    while start > 0 && separator(self.chars[start - 1]) {
                        start -= 1;
                    }
                    while start > 0 && !separator(self.chars[start - 1]) {
                        start -= 1;
                    }
                    self.chars.drain(start..self.cursor);
                    self.cursor = start;
                }
            }
        }
        // Any key but a deleting one keeps the text; moving ends the selection.
        self.selected = false;
    }
}

impl LineEdit {
    /// The line as drawn: a selected value reversed (the next key replaces it), else the text
    /// with the cursor on the character it is before (a block at the end).
    #[must_use]
    pub fn spans(&self) -> Vec<Span<'static>> {
        let cursor = Style::default().fg(Color::Black).bg(Color::Cyan);
        if self.selected {
            return vec![
                Span::styled(
                    self.text(),
                    Style::default().add_modifier(Modifier::REVERSED),
                ),
                Span::styled("█", Style::default().fg(Color::Cyan)),
            ];
        }
        let (before, after) = self.split();
        let mut rest = after.chars();
        match rest.next() {
            Some(c) => vec![
                Span::raw(before),
                Span::styled(c.to_string(), cursor),
                Span::raw(rest.collect::<String>()),
            ],
            None => vec![
                Span::raw(before),
                Span::styled("█", Style::default().fg(Color::Cyan)),
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn typed(line: &mut LineEdit, text: &str) {
        for c in text.chars() {
            line.insert(c);
        }
    }

    #[test]
    fn the_first_key_replaces_the_old_value() {
        // The margin 150, Enter, then 80: 80 mm, not 15080.
        let mut line = LineEdit::selected("150");
        assert!(line.is_selected());
        typed(&mut line, "80");
        assert_eq!(line.text(), "80");
        assert_eq!(line.cursor(), 2);
        assert!(!line.is_selected());
    }

    #[test]
    fn backspace_on_the_selection_clears_it_then_deletes_one_character() {
        let mut line = LineEdit::selected("150");
        line.backspace();
        assert_eq!(line.text(), "");
        typed(&mut line, "123");
        line.backspace();
        assert_eq!(line.text(), "12");
    }

    #[test]
    fn cursor_keys_keep_the_value_and_edit_where_the_cursor_is() {
        let mut line = LineEdit::selected("150");
        line.key(LineKey::End);
        assert!(!line.is_selected());
        typed(&mut line, "0");
        assert_eq!(line.text(), "1500");
        line.key(LineKey::Home);
        typed(&mut line, "-");
        assert_eq!(line.text(), "-1500");
        // "-|1500": two right, "-15|00"; Delete takes the 0 under the cursor.
        line.key(LineKey::Right);
        line.key(LineKey::Right);
        line.key(LineKey::Delete);
        assert_eq!(line.text(), "-150");
        assert_eq!(line.split(), ("-15".to_string(), "0".to_string()));
        // "-1|50": Backspace takes the 1 before the cursor.
        line.key(LineKey::Left);
        line.backspace();
        assert_eq!(line.text(), "-50");
        assert_eq!(line.cursor(), 1);
        // Left from a selection goes to its start, Right to its end.
        let mut line = LineEdit::selected("abc");
        line.key(LineKey::Left);
        assert_eq!(line.cursor(), 0);
        typed(&mut line, "x");
        assert_eq!(line.text(), "xabc");
        let mut line = LineEdit::selected("abc");
        line.key(LineKey::Right);
        typed(&mut line, "d");
        assert_eq!(line.text(), "abcd");
    }

    #[test]
    fn ctrl_u_clears_before_the_cursor_and_ctrl_k_after_it() {
        let mut line = LineEdit::selected("configs/cell.toml");
        line.key(LineKey::End);
        line.key(LineKey::ClearBefore);
        assert_eq!(line.text(), "");
        // From the middle: only what is before the cursor.
        let mut line = LineEdit::selected("abcdef");
        line.key(LineKey::End);
        line.key(LineKey::Left);
        line.key(LineKey::Left);
        line.key(LineKey::ClearBefore);
        assert_eq!((line.text(), line.cursor()), ("ef".to_string(), 0));
        let mut line = LineEdit::selected("abcdef");
        line.key(LineKey::Home);
        line.key(LineKey::Right);
        line.key(LineKey::ClearAfter);
        assert_eq!(line.text(), "a");
        // On the selection, both clear it.
        let mut line = LineEdit::selected("abc");
        line.key(LineKey::ClearBefore);
        assert_eq!(line.text(), "");
    }

    #[test]
    fn ctrl_w_deletes_one_word_or_one_path_component() {
        let mut line = LineEdit::selected("configs/holds-beat-delay.toml");
        line.key(LineKey::End);
        line.key(LineKey::DeleteWord);
        assert_eq!(line.text(), "configs/");
        typed(&mut line, "mine.toml");
        assert_eq!(line.text(), "configs/mine.toml");
        line.key(LineKey::DeleteWord);
        line.key(LineKey::DeleteWord);
        assert_eq!(line.text(), "");
        let mut line = LineEdit::selected("samples robot 2.csv");
        line.key(LineKey::End);
        line.key(LineKey::DeleteWord);
        assert_eq!(line.text(), "samples robot ");
        line.key(LineKey::DeleteWord);
        assert_eq!(line.text(), "samples ");
    }

    #[test]
    fn characters_are_characters_not_bytes() {
        let mut line = LineEdit::selected("θ1 °");
        line.key(LineKey::End);
        line.backspace();
        assert_eq!(line.text(), "θ1 ");
        line.key(LineKey::Home);
        line.key(LineKey::Delete);
        assert_eq!(line.text(), "1 ");
    }

    #[test]
    fn an_empty_value_is_not_selected_and_the_line_has_a_limit() {
        let mut line = LineEdit::selected("");
        assert!(!line.is_selected());
        for _ in 0..MAX_CHARS + 10 {
            line.insert('9');
        }
        assert_eq!(line.text().chars().count(), MAX_CHARS);
    }
}
