//! # wheelwear
//!
//! Railway wheel profile wear prediction. The library holds the physics, stage by stage as in
//! `ARCHITECTURE.md`: profiles → geometry → contact → wear, with track, vehicle and dynamics
//! feeding the long-term wear loop, and reports at the end. SI units inside (m, N, s, kg, rad).

pub mod builtin;
pub mod contact;
pub mod dynamics;
pub mod error_line;
pub mod geometry;
pub mod life;
pub mod longterm;
pub mod output;
pub mod profile;
pub mod report;
pub mod study;
pub mod track;
pub mod vehicle;
pub mod wear;
pub mod wheel_rail;
