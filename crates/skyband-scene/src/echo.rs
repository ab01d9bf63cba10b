//! User strings echoed in messages are cut to a sane length: a 1 MB key
//! must not make a 2 MB error message.

/// Most characters of one user string (or one word of a message) echoed.
pub const MAX_ECHO_CHARS: usize = 200;

/// `text`, cut to [`MAX_ECHO_CHARS`] characters with an ellipsis.
pub fn shorten(text: &str) -> String {
    match text.char_indices().nth(MAX_ECHO_CHARS) {
        None => text.to_owned(),
        Some((at, _)) => format!("{}…", &text[..at]),
    }
}

/// `message` with every word (run of non-whitespace) longer than
/// [`MAX_ECHO_CHARS`] cut with an ellipsis; whitespace is kept as it is.
pub fn shorten_words(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(4096));
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        out.push_str(&shorten(word));
        word.clear();
    };
    for c in message.chars() {
        if c.is_whitespace() {
            flush(&mut word, &mut out);
            out.push(c);
        } else {
            word.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_words_are_cut_and_short_ones_kept() {
        assert_eq!(shorten("abc"), "abc");
        let long = "é".repeat(MAX_ECHO_CHARS + 5);
        let cut = shorten(&long);
        assert_eq!(cut.chars().count(), MAX_ECHO_CHARS + 1);
        assert!(cut.ends_with('…'));
        let m = format!(
            "x.toml:3: unknown key `{}`, expected one of `a`",
            "k".repeat(1 << 20)
        );
        let s = shorten_words(&m);
        assert!(s.len() < 400, "{}", s.len());
        assert!(s.starts_with("x.toml:3: unknown key `kkk"));
        assert!(s.ends_with("…, expected one of `a`") || s.ends_with("expected one of `a`"));
        assert_eq!(shorten_words("a  b\nc"), "a  b\nc");
    }
}
