//! The cells the directional gyro's bench tables share.

/// "−5.2124" or "—".
pub fn opt(x: Option<f64>, prec: usize) -> String {
    x.map(|v| format!("{v:.prec$}")).unwrap_or_else(|| "—".to_string())
}
