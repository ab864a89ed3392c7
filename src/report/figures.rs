//! The paper's figures (in progress).
use super::{PhysicalSummary, ReportError, Resolution};
use std::path::{Path, PathBuf};

/// Write every figure to `dir`.
pub fn write_all(_dir: &Path, _physical: &[PhysicalSummary], _simplified: &[PhysicalSummary], _res: &Resolution, _progress: &mut dyn FnMut(&str)) -> Result<Vec<PathBuf>, ReportError> {
    Ok(Vec::new())
}
