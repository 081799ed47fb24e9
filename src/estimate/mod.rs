//! Estimates from observed time series (multibody or simplified alike).

pub mod drift;
pub mod harmonics;
pub mod quality;
pub mod received;
pub mod swing;
