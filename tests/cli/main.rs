//! The `nanoswim` command line, the figures, the examples and the numbers quoted in the docs.
//!
//! One test binary per area (each binary links the whole crate; fewer binaries build faster).

#[path = "../common/mod.rs"]
mod common;

mod cli_errors;
mod cli_map;
mod cli_orbit;
mod cli_paper;
mod cli_simulate;
mod cli_summary;
mod docs_numbers;
mod examples_run;
mod plot_charts;
mod plot_gallery;
mod plot_heatmap;
mod robustness;
