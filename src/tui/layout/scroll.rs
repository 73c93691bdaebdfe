//! Scrolling arithmetic: which rows a pane shows, and how far it can scroll.

/// The rows a pane of `inner_height` rows shows from `scroll`: `(first, shown)`.
#[must_use]
pub fn window(total: usize, inner_height: usize, scroll: usize) -> (usize, usize) {
    let shown = total.min(inner_height);
    let first = scroll.min(total - shown);
    (first, shown)
}

/// The largest useful scroll offset for `total` rows in `inner_height`.
#[must_use]
pub fn max_scroll(total: usize, inner_height: usize) -> usize {
    total.saturating_sub(inner_height)
}
