//! The paper's simplified model: closed forms and its equations integrated in time. Nothing
//! here touches MuJoCo; the multibody model is held against these.

pub mod analytic;
pub mod closed_forms;
pub mod gains;
pub mod gimbal_forms;
pub mod gimbal_loop;
pub mod simplified;
pub mod slow_loop;
pub mod turn;
pub mod validity;
