//! From byte offsets in the TOML text to lines, columns and key paths.

use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// 1-based line of byte `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    let offset = offset.min(text.len());
    text.as_bytes()[..offset]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// 1-based (line, column) of byte `offset`; the column counts characters.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        line_of(text, offset),
        before[line_start..].chars().count() + 1,
    )
}

/// One key of a dotted path, quoted the way TOML would need it.
pub(crate) fn key_segment(name: &str) -> String {
    let bare = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        name.to_owned()
    } else {
        format!("{name:?}")
    }
}

/// The key path (`mesh[1].file`, `materials.wall`) of the most specific
/// entry of `root` whose key or value spans byte `offset`.
pub(crate) fn key_path_at(root: &DeTable<'_>, offset: usize) -> Option<String> {
    let mut best = Best::default();
    let mut path = Vec::new();
    walk_table(root, offset, &mut path, &mut best);
    best.path
}

#[derive(Default)]
struct Best {
    depth: usize,
    width: usize,
    path: Option<String>,
}

impl Best {
    fn offer(&mut self, path: &[String], span: Range<usize>) {
        let depth = path.len();
        let width = span.len();
        if self.path.is_none() || depth > self.depth || (depth == self.depth && width < self.width)
        {
            self.depth = depth;
            self.width = width;
            self.path = Some(join(path));
        }
    }
}

fn join(path: &[String]) -> String {
    let mut out = String::new();
    for seg in path {
        if !seg.starts_with('[') && !out.is_empty() {
            out.push('.');
        }
        out.push_str(seg);
    }
    out
}

fn contains(span: &Range<usize>, offset: usize) -> bool {
    span.contains(&offset) || (span.is_empty() && span.start == offset)
}

fn walk_table(table: &DeTable<'_>, offset: usize, path: &mut Vec<String>, best: &mut Best) {
    for (key, value) in table.iter() {
        path.push(key_segment(key.get_ref()));
        for span in [key.span(), value.span()] {
            if contains(&span, offset) {
                best.offer(path, span);
            }
        }
        walk_value(value.get_ref(), offset, path, best);
        path.pop();
    }
}

fn walk_value(value: &DeValue<'_>, offset: usize, path: &mut Vec<String>, best: &mut Best) {
    match value {
        DeValue::Table(table) => walk_table(table, offset, path, best),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                path.push(format!("[{i}]"));
                let span = item.span();
                if contains(&span, offset) {
                    best.offer(path, span);
                }
                walk_value(item.get_ref(), offset, path, best);
                path.pop();
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(text: &str, needle: &str) -> Option<String> {
        let root = DeTable::parse(text).unwrap();
        key_path_at(root.get_ref(), text.find(needle).unwrap())
    }

    #[test]
    fn finds_nested_keys_and_array_indices() {
        let text = "[sky]\nmodel = 'x'\n[[mesh]]\nfile = 'a'\n[[mesh]]\nfile = 'b'\n\
                    translate = [1, 2, 3]\n[materials.\"my wall\"]\nreflectance = 0.5\n";
        assert_eq!(path(text, "'x'").as_deref(), Some("sky.model"));
        assert_eq!(path(text, "'b'").as_deref(), Some("mesh[1].file"));
        assert_eq!(path(text, "2, 3").as_deref(), Some("mesh[1].translate[1]"));
        assert_eq!(
            path(text, "0.5").as_deref(),
            Some("materials.\"my wall\".reflectance")
        );
    }

    #[test]
    fn lines_and_columns_are_one_based() {
        let text = "a = 1\nbé = 2\n";
        assert_eq!(line_col(text, 0), (1, 1));
        assert_eq!(line_col(text, text.find('=').unwrap()), (1, 3));
        let second = text.rfind('=').unwrap();
        assert_eq!(line_col(text, second), (2, 4));
        assert_eq!(line_of(text, text.len()), 3);
    }
}
