//! Text from a study (its name and description, ship names, file paths, reasons, anything read
//! from an input file or a `verdict.json`) as it is written into `verdict.md` and `report.md`:
//! escaped so that it is shown as written and can never become Markdown structure (a table
//! column, a heading, a list, a link, emphasis) or raw HTML.
//!
//! The syntax escaped is that of CommonMark 0.31.2 with the GitHub Flavored Markdown tables and
//! strikethrough (GFM spec 0.29): backslash escapes (§2.4) for ASCII punctuation and entity
//! references (§2.5) for `<`, `>` and `&`, so that no raw HTML (§6.6) passes.

use std::borrow::Cow;

use crate::config::display::printable;

/// `s` as Markdown inline text that can stand anywhere on a line, including its start and a
/// table cell:
///
/// - line breaks, tabs and form feeds become spaces (a line break could start a heading or end a table
///   row), other control characters visible escapes ([`printable`]);
/// - `<`, `>`, `&` become `&lt;`, `&gt;`, `&amp;`, so no HTML tag, comment or entity passes;
/// - `\`, `|` (a table column), `#` (a heading), `*`, `` ` ``, `~` (emphasis, code,
///   strikethrough) are backslash-escaped, and `_` unless it stands inside a word (where it
///   cannot open or close emphasis, CommonMark §6.2, so `V_ref` stays as it is);
/// - `]` before `(`, `[` or `:` (what makes a link, an image or a link definition; a bare
///   `[engine]` stays as it is);
/// - at the start, a list marker (`-`, `+`, `1.`, `1)` before a space or the end) and a line
///   of `-` or `=` (a thematic break, a setext underline), after leading spaces are dropped
///   (four would start a code block); `-5` or `1.000` stay as they are.
///
/// Text without any of these is returned unchanged, so ordinary names print as before.
pub(crate) fn text(s: &str) -> String {
    let flat: String = s
        .chars()
        .map(|c| if c.is_ascii_whitespace() { ' ' } else { c })
        .collect();
    let shown = printable(&flat);
    let trimmed = shown.trim_start_matches(' ');
    let chars: Vec<char> = trimmed.chars().collect();
    let mut out = String::with_capacity(trimmed.len() + 8);
    // Digits that open the text, for an ordered-list marker `1.` or `1)`.
    let lead_digits = chars.iter().take_while(|c| c.is_ascii_digit()).count();
    // A line of only `-` or `=` (and spaces) is a thematic break or a setext underline.
    let rule = !chars.is_empty() && chars.iter().all(|c| matches!(c, '-' | '=' | ' '));
    for (i, &c) in chars.iter().enumerate() {
        let before = i.checked_sub(1).map(|j| chars[j]);
        let after = chars.get(i + 1).copied();
        let alnum = |x: Option<char>| x.is_some_and(char::is_alphanumeric);
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '\\' | '|' | '#' | '*' | '`' | '~' => {
                out.push('\\');
                out.push(c);
            }
            '_' if !(alnum(before) && alnum(after)) => out.push_str("\\_"),
            ']' if matches!(after, Some('(' | '[' | ':')) => out.push_str("\\]"),
            '-' | '+' | '=' if i == 0 && (matches!(after, None | Some(' ')) || rule) => {
                out.push('\\');
                out.push(c);
            }
            '.' | ')'
                if i > 0
                    && i == lead_digits
                    && lead_digits <= 9
                    && matches!(after, None | Some(' ')) =>
            {
                out.push('\\');
                out.push(c);
            }
            c => out.push(c),
        }
    }
    out
}

/// `s` as [`text`], borrowed when nothing needs escaping.
pub(crate) fn cell(s: &str) -> Cow<'_, str> {
    let t = text(s);
    if t == s {
        Cow::Borrowed(s)
    } else {
        Cow::Owned(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_text_is_unchanged() {
        for s in [
            "installed",
            "epl-75",
            "head_sea.v2",
            "KVLCC2",
            "/work/studies/ships/s175_low_gm.toml",
            "n/a (no [engine])",
            "pass (25520 of 29000 kW)",
            "ok 1, diverged 2",
            "≤ 12000",
            "Attained EEDI (MEPC.364(79): P_ME = 0.75 MCR, V_ref at that power)",
            "[0.207, 1.000]",
            "2 variants",
            "1.000",
            "-12.5",
        ] {
            assert_eq!(text(s), s);
        }
    }

    #[test]
    fn markup_is_escaped() {
        assert_eq!(
            text("| <script>alert(1)</script>\n# Heading"),
            "\\| &lt;script&gt;alert(1)&lt;/script&gt; \\# Heading"
        );
        assert_eq!(text("# H"), "\\# H");
        assert_eq!(
            text("*b* _e_ `c` ~~s~~"),
            "\\*b\\* \\_e\\_ \\`c\\` \\~\\~s\\~\\~"
        );
        assert_eq!(
            text("[x](http://e) ![i][r] [d]: u"),
            "[x\\](http://e) ![i\\][r] [d\\]: u"
        );
        assert_eq!(text("a &amp; b\\"), "a &amp;amp; b\\\\");
        assert_eq!(text("- item"), "\\- item");
        assert_eq!(text("    + item"), "\\+ item");
        assert_eq!(text("==="), "\\===");
        assert_eq!(text("2026. year"), "2026\\. year");
        assert_eq!(text("---"), "\\---");
        assert_eq!(text("-"), "\\-");
        assert_eq!(text("-5"), "-5");
        assert_eq!(text("1.000"), "1.000");
        assert_eq!(text("+x"), "+x");
        assert_eq!(text("3) x"), "3\\) x");
        assert_eq!(text("a-b 1. c"), "a-b 1. c");
        // The escape's backslash is itself escaped: the page shows `red\u{1b}[31m`.
        assert_eq!(text("red\u{1b}[31m"), "red\\\\u{1b}[31m");
        assert_eq!(text("a\r\nb\tc"), "a  b c");
    }

    #[test]
    fn cells_borrow_when_nothing_is_escaped() {
        assert!(matches!(cell("installed"), Cow::Borrowed("installed")));
        assert_eq!(cell("a|b"), "a\\|b");
    }
}
