//! The one place where text derived from an input (a file name, a TOML key, a CSV cell, a joint
//! or topic name, an error message quoting any of them) is escaped on its way out: to a
//! terminal ([`terminal`], and the print macros `outln!`, `out!` and `errln!`, the only way
//! the library prints: `clippy.toml` disallows `println!` and its kin), into a Markdown table
//! cell ([`md_cell`]), and into `junit.xml`. A control character (ESC, a carriage return, a
//! backspace, a bidi override) is shown escaped as Rust writes it, `\u{1b}`, so no input can
//! clear a screen, colour a line or overwrite one; text without one is unchanged.

use std::borrow::Cow;

/// Whether `c` must be shown escaped: a control character other than a newline and a tab (which
/// cosim's own messages use), or a Unicode bidi control (which can reorder what a line shows).
fn hidden(c: char) -> bool {
    (c.is_control() && c != '\n' && c != '\t')
        || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `text` with every control character but a newline and a tab shown escaped (`\u{1b}`):
/// what a terminal gets.
pub fn terminal(text: &str) -> Cow<'_, str> {
    if !text.chars().any(hidden) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if hidden(c) {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// `text` as one cell of a Markdown table: escaped for a terminal, a newline (CRLF too) or a
/// tab a space, and `|` escaped (`\|`), so the row keeps its cells.
pub fn md_cell(text: &str) -> String {
    terminal(&text.replace("\r\n", " "))
        .replace(['\n', '\t'], " ")
        .replace('|', "\\|")
}

/// Prints one line to stdout, escaped by [`terminal`].
pub fn print_out(text: &str, newline: bool) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    // A closed stdout ends the process through SIGPIPE (see `cli::prepare_process`); any
    // other failure to print is not the run's failure.
    let _ = o.write_all(terminal(text).as_bytes());
    if newline {
        let _ = o.write_all(b"\n");
    }
}

/// Prints one line to stderr, escaped by [`terminal`].
pub fn print_err(text: &str) {
    use std::io::Write;
    let mut e = std::io::stderr().lock();
    let _ = e.write_all(terminal(text).as_bytes());
    let _ = e.write_all(b"\n");
}

/// `println!`, escaped: the line goes through [`terminal`].
macro_rules! outln {
    () => { $crate::text::print_out("", true) };
    ($($a:tt)*) => { $crate::text::print_out(&format!($($a)*), true) };
}

/// `print!`, escaped: the text goes through [`terminal`].
macro_rules! out {
    ($($a:tt)*) => { $crate::text::print_out(&format!($($a)*), false) };
}

/// `eprintln!`, escaped: the line goes through [`terminal`].
macro_rules! errln {
    ($($a:tt)*) => { $crate::text::print_err(&format!($($a)*)) };
}

pub(crate) use {errln, out, outln};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controls_are_shown_escaped_and_plain_text_is_unchanged() {
        assert_eq!(terminal("a\u{1b}[2Jb\rc"), "a\\u{1b}[2Jb\\u{d}c");
        assert_eq!(terminal("line\n\tnext"), "line\n\tnext");
        assert!(matches!(terminal("μ = 0.355 — ok"), Cow::Borrowed(_)));
        assert_eq!(terminal("x\u{202e}y"), "x\\u{202e}y");
        assert_eq!(md_cell("a|b\nc\u{1b}"), "a\\|b c\\u{1b}");
    }
}
