//! The variants of a bench interleaved over the repetitions: inside every repetition each
//! variant runs once, and the order rotates from one repetition to the next, so that a slow
//! drift of the shared machine's load hits all of them alike.

/// The order of the variants in repetition `rep`: `rep % variants` first, then the next ones,
/// round.
pub fn order(rep: usize, variants: usize) -> impl Iterator<Item = usize> {
    (0..variants).map(move |k| (rep + k) % variants)
}
