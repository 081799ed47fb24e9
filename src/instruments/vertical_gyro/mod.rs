//! The vertical gyro (gyro horizon): a rotor with its spin axis held vertical by an erection
//! system, its case in roll and pitch gimbals on the deck (models/vertical_gyro.xml,
//! docs/vertical-gyro.md).

pub mod erection;
pub mod keys;
pub mod plant;
pub mod theory;

#[cfg(test)]
mod theory_tests;
