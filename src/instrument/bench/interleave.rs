//! The variants of a bench interleaved over the repetitions: inside every repetition each
//! variant runs once, and the order rotates from one repetition to the next, so that a slow
//! drift of the shared machine's load hits all of them alike.

use crate::base::error::RigError;
use crate::instrument::bench::clock::Timing;

/// The order of the variants in repetition `rep`: `rep % variants` first, then the next ones,
/// round.
pub fn order(rep: usize, variants: usize) -> impl Iterator<Item = usize> {
    (0..variants).map(move |k| (rep + k) % variants)
}

/// Runs `variants` variants `reps` times each, in the [`order`] of each repetition; `time(v)`
/// times variant `v` once (`None`: it has no timing, as a model that is missing). Returns each
/// variant's timings in repetition order.
pub fn interleave(
    reps: usize,
    variants: usize,
    mut time: impl FnMut(usize) -> Result<Option<Timing>, RigError>,
) -> Result<Vec<Vec<Timing>>, RigError> {
    let mut t: Vec<Vec<Timing>> = vec![Vec::new(); variants];
    for rep in 0..reps {
        for v in order(rep, variants) {
            if let Some(x) = time(v)? {
                t[v].push(x);
            }
        }
    }
    Ok(t)
}
