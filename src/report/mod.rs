//! Reports: figures drawn with plotters to PNG and SVG (no system libraries), and the report index.

pub mod case_figures;
pub mod class_figures;
pub mod figure;
pub mod life;
pub mod life_figures;
mod life_page;
pub mod seed;
pub mod study;
pub mod study_figures;
mod study_page;
mod study_tables;
pub mod wear_figures;

pub use figure::{Figure, FigureError, Heatmap, Panel, Series, Style, save};
