//! The per-job detail files (`detail/<job_id>.json`): root locus and bifurcation data, as
//! the results contract (`hunting-results`) types them; read here with the report's errors.

use std::path::Path;

pub use hunting_results::detail::{
    Attractor, AttractorKind, BifurcationPoint, BranchState, CycleBranch, LinearDetail,
    MaxRealPart, NonlinearDetail, RootLocus, ShootingOrbit,
};

use crate::ReportError;

/// Reads a linear detail file.
pub fn read_linear(path: &Path) -> Result<LinearDetail, ReportError> {
    Ok(LinearDetail::read(path)?)
}

/// Reads a nonlinear detail file and checks that its branches refer to one another
/// consistently (`joins` names another branch's `index`; at most one is adopted).
pub fn read_nonlinear(path: &Path) -> Result<NonlinearDetail, ReportError> {
    Ok(NonlinearDetail::read(path)?)
}
