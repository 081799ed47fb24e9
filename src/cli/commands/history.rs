//! `rig runs` and `rig diff`: the run history for people (crate::tools::runs).

use crate::base::error::RigError;
use crate::output::history;

/// `rig runs [NAME]`.
pub fn runs_cmd(name: Option<&str>, runs_dir: &std::path::Path) -> Result<i32, RigError> {
    print!("{}", crate::tools::runs::list(runs_dir, name)?);
    Ok(0)
}

/// `rig diff RUN_A RUN_B`.
pub fn diff_cmd(a: &str, b: &str, runs_dir: &std::path::Path) -> Result<i32, RigError> {
    let (pa, pb) = (history::resolve(a, runs_dir)?, history::resolve(b, runs_dir)?);
    let read = |p: &std::path::Path| history::read_summary(p).map(crate::tools::runs::comparable);
    let (va, vb) = (read(&pa)?, read(&pb)?);
    print!(
        "{}",
        crate::tools::runs::diff(&pa.display().to_string(), &va, &pb.display().to_string(), &vb)
    );
    Ok(0)
}
