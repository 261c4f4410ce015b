//! Text from input files as it may be shown on a terminal: a ship name, a file name or a value
//! in an error message can hold control characters, and ECMA-48 escape sequences (ESC `[`
//! ... for colours, cursor moves, window titles; C1 CSI U+009B) would be obeyed by the
//! terminal instead of shown. [`printable`] turns every control character into a visible
//! escape, so the terminal shows what the file holds.

use std::borrow::Cow;

/// Whether `c` is a control character: C0 (U+0000–U+001F), DEL (U+007F) or C1
/// (U+0080–U+009F), the ranges of ISO/IEC 6429 (ECMA-48 §5).
fn is_control(c: char) -> bool {
    c.is_control()
}

/// `text` with every control character (C0 including newline and tab, DEL, C1) written as
/// a visible Rust-style escape, `\u{1b}` for ESC; borrowed when there is none (the common
/// case), so that ordinary text is printed unchanged and without a copy.
pub fn printable(text: &str) -> Cow<'_, str> {
    if !text.chars().any(is_control) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if is_control(c) {
            out.push_str(&format!("\\u{{{:x}}}", u32::from(c)));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// A message of several lines made [`printable`] line by line: its own line breaks are kept,
/// every other control character is escaped.
pub fn printable_lines(text: &str) -> Cow<'_, str> {
    if !text.chars().any(|c| c != '\n' && is_control(c)) {
        return Cow::Borrowed(text);
    }
    Cow::Owned(
        text.split('\n')
            .map(printable)
            .collect::<Vec<_>>()
            .join("\n"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_become_visible_escapes() {
        assert_eq!(
            printable("KVLCC2\u{1b}[2J\u{1b}]0;pwned\u{7}"),
            "KVLCC2\\u{1b}[2J\\u{1b}]0;pwned\\u{7}"
        );
        assert_eq!(printable("a\u{9b}31mb"), "a\\u{9b}31mb");
        assert_eq!(printable("a\u{7f}b\u{0}c"), "a\\u{7f}b\\u{0}c");
        assert_eq!(
            printable("line\nbreak\ttab\r"),
            "line\\u{a}break\\u{9}tab\\u{d}"
        );
        for c in (0u32..0x20).chain(0x7f..0xa0).filter_map(char::from_u32) {
            let shown = printable(&c.to_string()).into_owned();
            assert!(shown.chars().all(|s| !s.is_control()), "{shown}");
        }
    }

    #[test]
    fn ordinary_text_is_borrowed_unchanged() {
        for s in ["KVLCC2", "S175 (low GM) – ≤ 5°", "", "a\\u{1b}"] {
            assert!(matches!(printable(s), Cow::Borrowed(t) if t == s));
        }
    }

    #[test]
    fn messages_keep_their_line_breaks() {
        assert_eq!(
            printable_lines("first `x\u{1b}[31m`\nsecond\t"),
            "first `x\\u{1b}[31m`\nsecond\\u{9}"
        );
        assert!(matches!(printable_lines("a\nb"), Cow::Borrowed("a\nb")));
    }
}
