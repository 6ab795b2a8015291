//! Results: the summary of every condition, and the files and text that show it.

mod files;
mod plot;
mod summary;
mod text;

pub use files::{prepare_output, write_outputs};
pub use summary::{ConditionSummary, Curves, Dist, PhaseSummary, Summary, TestSummary, summarize};
pub use text::human_summary;
