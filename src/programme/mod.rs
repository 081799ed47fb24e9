//! Test programmes: named tests, each a scenario with overrides (or a sweep or Monte-Carlo
//! set of them) and criteria with limits, run over the cores, resumable and shardable, judged,
//! and reported (HTML, Markdown, JSON, JUnit). The format: docs/programme.md.

pub mod cli;
pub mod criteria;
pub mod estimate;
pub mod html;
pub mod junit;
pub mod parse;
pub mod parse_criterion;
pub mod plots;
pub mod report;
pub mod results;
pub mod runner;
pub mod spec;
pub mod units;
pub mod write;
