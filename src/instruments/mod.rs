//! The instruments on the deck, one folder each: everything of one instrument (its model
//! contract, plant, pipeline, closed forms, summary, recording, plots and comparison).

pub mod directional_gyro;
pub mod gyrocompass;
