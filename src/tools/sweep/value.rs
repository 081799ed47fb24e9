//! A sweep's values and shards on the command line: `--values start:stop:step` or a comma
//! list, `--shard I/N`.

use crate::base::error::RigError;

/// `start:stop:step` (inclusive of stop within 1e-9 of a step) or a comma list.
pub fn parse_values(key: &str, spec: &str) -> Result<Vec<String>, RigError> {
    let bad = |why: String| RigError::input(format!("--values {spec:?} for {key}: {why}"));
    let parts: Vec<&str> = spec.split(':').collect();
    if parts.len() == 3 {
        let num =
            |s: &str| s.trim().parse::<f64>().map_err(|_| bad(format!("{s:?} is not a number")));
        let (a, b, step) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
        if !(a.is_finite() && b.is_finite() && step.is_finite()) || step == 0.0 {
            return Err(bad("expected start:stop:step with finite numbers and a step ≠ 0".into()));
        }
        // The range runs from start to stop, up or down (180:0:45 = 180, 135, …, 0): the
        // step's sign is not needed to say which way.
        let step = if b < a { -step.abs() } else { step.abs() };
        let n = ((b - a) / step + 1e-9).floor() as usize;
        if n > 100_000 {
            return Err(bad(format!("{} points is more than 100000", n + 1)));
        }
        // Values are formatted exactly (shortest round-trip) so rows are reproducible.
        return Ok((0..=n).map(|i| format!("{}", a + i as f64 * step)).collect());
    }
    if parts.len() != 1 {
        return Err(bad("expected start:stop:step or a comma list".into()));
    }
    let vals: Vec<String> = spec.split(',').map(|v| v.trim().to_string()).collect();
    if vals.iter().any(|v| v.is_empty()) {
        return Err(bad("empty value in the list".into()));
    }
    Ok(vals)
}

/// `I/N` (1-based) → (I, N).
pub fn parse_shard(s: &str) -> Result<(usize, usize), RigError> {
    let bad = || RigError::input(format!("--shard {s:?}: expected I/N with 1 ≤ I ≤ N, e.g. 2/4"));
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) =
        (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Value lists and ranges, and shard specs, parse; malformed ones are refused.
    #[test]
    fn values_spec_parses_ranges_and_lists() {
        assert_eq!(parse_values("k", "0:360:90").unwrap(), ["0", "90", "180", "270", "360"]);
        assert_eq!(parse_values("k", "0:1:0.25").unwrap().len(), 5);
        assert_eq!(parse_values("k", "ideal, pendulum").unwrap(), ["ideal", "pendulum"]);
        assert_eq!(parse_values("k", "180:0:45").unwrap(), ["180", "135", "90", "45", "0"]);
        assert_eq!(parse_values("k", "180:0:-45").unwrap(), parse_values("k", "180:0:45").unwrap());
        assert_eq!(parse_values("k", "1:0:0.25").unwrap(), ["1", "0.75", "0.5", "0.25", "0"]);
        for bad in ["0:1:0", "a:1:1", "0:1", "1,,2", "0:inf:1"] {
            assert!(parse_values("k", bad).is_err(), "{bad}");
        }
        assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
        for bad in ["0/2", "3/2", "1", "x/2"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
