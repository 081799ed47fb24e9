//! The paper's simplified model: closed forms and its equations integrated in time. Nothing
//! here touches MuJoCo; the multibody model is held against these.

pub mod analytic;
pub mod closed_forms;
pub mod gains;
pub mod simplified;
pub mod turn;
pub mod validity;
