//! Presentation: the numbers, tables, CSV/JSON records and figures that the
//! `nanoswim` command-line tool prints and writes.
//!
//! This layer computes nothing of its own: every number comes from
//! [`crate::analysis`] (continued branches, stability, `omega_0`, step-out)
//! or [`crate::branches`] (closed forms, optima), and every picture is drawn
//! by [`crate::plot`].
//!
//! * [`summary`]: the key numbers of one parameter set ([`Summary`],
//!   [`PhysicalSummary`]).
//! * [`json`]: their JSON records (the exact keys of `nanoswim summary --json`
//!   and `nanoswim physical --json`).
//! * [`csv`]: every continued point of a diagram as one CSV row.
//! * [`figures`]: the paper's figures built from a diagram and closed forms.
//! * [`planar`]: the planar tumbling figures (phase and eigenvalues of both states).
//! * [`asynchronous`]: the asynchronous regime's figures (mean speed across
//!   the regimes, the paper's time series, one orbit).
//! * [`paper`]: the whole `nanoswim paper` run: table beside the paper's claims, figures.

pub mod asynchronous;
pub mod csv;
pub mod cycle_fold;
pub mod figures;
pub mod json;
pub mod maps;
pub mod paper;
pub mod planar;
pub mod summary;

pub use summary::{
    summarize, summarize_physical, BranchPointInfo, PhysicalSummary, Resolution, StepOutInfo,
    Summary,
};

use thiserror::Error;

/// Why a report could not be produced.
#[derive(Debug, Error)]
pub enum ReportError {
    /// Invalid model parameters.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// The analysis (continuation) failed.
    #[error(transparent)]
    Analysis(#[from] crate::analysis::AnalysisError),
    /// A closed-form solver failed.
    #[error(transparent)]
    Branch(#[from] crate::branches::BranchError),
    /// Drawing a figure failed.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// Writing a file failed.
    #[error("I/O error at {path}: {source}")]
    Io {
        /// The file concerned.
        path: std::path::PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Anything else (a missing branch, bad options).
    #[error("{0}")]
    Invalid(String),
}
