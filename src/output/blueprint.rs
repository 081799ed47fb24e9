//! The default viewer layout, sent inside every recording (rerun 0.36 Rust blueprint API):
//! left, the rig in 3-D (world) above the instrument seen from its case; right, α − α₀ with
//! the closed-form drift line, β, and tabs with the other plots and the context documents.

use crate::output::paths::plot;
use rerun::blueprint::{Blueprint, Horizontal, Spatial3DView, Tabs, TextDocumentView, TimeSeriesView, Vertical};

/// The layout; `instrument_path` is the entity of the instrument case (the second 3-D view's
/// origin, so the gimbal is seen from the case and its ±3° motion relative to it is visible).
pub fn default_blueprint(instrument_path: &str) -> Blueprint {
    let world = Spatial3DView::new("rig (world, z up)").with_origin("/rig");
    let instrument = Spatial3DView::new("instrument, seen from its case").with_origin(format!("/{instrument_path}"));
    let ts = |title: &str, subtree: &str| TimeSeriesView::new(title).with_origin(format!("/plots/{subtree}"));
    let others = Tabs::new([
        ts("gimbal angles and heading error (deg)", plot::GIMBAL).into(),
        ts("horizon sensor (deg)", plot::SENSOR).into(),
        ts("correction torque (N·m)", plot::TORQUE).into(),
        ts("integrator / north velocity (m/s)", plot::VELOCITY).into(),
        ts("deck attitude (deg)", plot::DECK).into(),
        TextDocumentView::new("summary").with_origin("/context/summary").into(),
        TextDocumentView::new("scenario").with_origin("/context/scenario").into(),
        TextDocumentView::new("model").with_origin("/context/model").into(),
    ]);
    let left = Vertical::new([world.into(), instrument.into()]);
    let right = Vertical::new([
        ts("azimuth drift α − α₀ and closed form ω·t (deg)", plot::AZIMUTH).into(),
        ts("tilt β (deg)", plot::TILT).into(),
        others.into(),
    ]);
    Blueprint::new(Horizontal::new([left.into(), right.into()]))
}
