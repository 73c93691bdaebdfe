//! How deep an XML document nests, measured before any XML parser sees it: a URDF or a COLLADA
//! mesh 20,000 elements deep would overflow a recursive parser's stack (an abort, not an
//! error), so it is refused up front at [`crate::input::limits::MAX_XML_DEPTH`].
//!
//! The scan is one pass over the bytes: comments, CDATA sections, processing instructions and
//! declarations (`<!DOCTYPE …>`, with their internal subset) are stepped over, quoted attribute
//! values may hold `>`, and `<a/>` opens nothing.

/// The first place where the elements nest deeper than `limit`: the byte offset of the tag
/// that goes one too deep. `None` when the document stays within it (or is not XML enough to
/// tell: the parser then says what is wrong).
#[must_use]
pub fn too_deep(text: &[u8], limit: usize) -> Option<usize> {
    let mut depth = 0usize;
    let mut i = 0;
    while let Some(rel) = text
        .get(i..)
        .and_then(|rest| rest.iter().position(|&b| b == b'<'))
    {
        let at = i + rel;
        let rest = text.get(at..).unwrap_or(&[]);
        let skip_past = |end: &[u8]| find(rest, end).map_or(text.len(), |k| at + k + end.len());
        if rest.starts_with(b"<!--") {
            i = skip_past(b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_past(b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_past(b"?>");
        } else if rest.starts_with(b"<!") {
            i = at + declaration_len(rest);
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_past(b">");
        } else {
            let len = tag_len(rest);
            let self_closing = len >= 2 && rest.get(len - 2) == Some(&b'/');
            if !self_closing {
                depth += 1;
                if depth > limit {
                    return Some(at);
                }
            }
            i = at + len;
        }
    }
    None
}

/// Where `needle` first starts in `haystack`.
fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// The length of a start tag, through its `>`, with quoted values stepped over (the whole
/// rest when it never closes).
fn tag_len(tag: &[u8]) -> usize {
    let mut quote: Option<u8> = None;
    for (k, &b) in tag.iter().enumerate() {
        match (quote, b) {
            (Some(q), b) if b == q => quote = None,
            (Some(_), _) => {}
            (None, b'"' | b'\'') => quote = Some(b),
            (None, b'>') => return k + 1,
            (None, _) => {}
        }
    }
    tag.len()
}

/// The length of a `<!…>` declaration, with its `[…]` internal subset and quoted values.
fn declaration_len(decl: &[u8]) -> usize {
    let mut quote: Option<u8> = None;
    let mut brackets = 0usize;
    for (k, &b) in decl.iter().enumerate() {
        match (quote, b) {
            (Some(q), b) if b == q => quote = None,
            (Some(_), _) => {}
            (None, b'"' | b'\'') => quote = Some(b),
            (None, b'[') => brackets += 1,
            (None, b']') => brackets = brackets.saturating_sub(1),
            (None, b'>') if brackets == 0 => return k + 1,
            (None, _) => {}
        }
    }
    decl.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_counts_open_elements_only() {
        let doc = br#"<?xml version="1.0"?><!-- <a><a><a> --><!DOCTYPE r [<!ENTITY e "<x>">]>
            <r a="1 > 0"><b/><c><![CDATA[<d><d>]]></c><e></e></r>"#;
        assert_eq!(too_deep(doc, 2), None);
        assert!(too_deep(doc, 1).is_some());
        let deep = "<a>".repeat(20_000);
        assert_eq!(too_deep(deep.as_bytes(), 256), Some(256 * 3));
        assert_eq!(too_deep(b"", 0), None);
    }
}
