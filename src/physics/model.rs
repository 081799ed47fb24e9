//! Loading an MJCF into MuJoCo, for every instrument's plant: a file or a built-in model,
//! MuJoCo's whole message when it does not load; and the inertia of a body about an axis.

use mujoco_rs::prelude::*;
use nalgebra::Vector3;

/// Size of the buffer MuJoCo writes a load error into: its messages name the element, line
/// and file (a long path makes them long); mujoco-rs's own buffer keeps only 99 characters.
const MODEL_ERROR_BUF_LEN: usize = 8192;

/// Loads the MJCF at `path` (a file, or `builtin:NAME`, crate::config::builtin::MODELS) and
/// compiles it. On failure the error is MuJoCo's complete message, read from `mj_loadXML` with a
/// large buffer.
pub fn load_model(path: &str) -> Result<MjModel, String> {
    crate::physics::messages::install();
    let loaded = match model_text(path)? {
        Some(text) => MjModel::from_xml_string(text),
        None => MjModel::from_xml(path),
    };
    // Only a failed load is repeated, with the large buffer (parsing is deterministic).
    loaded.map_err(|e| full_load_error(path).unwrap_or_else(|| e.to_string()))
}

/// The MJCF text of a built-in model, `builtin:NAME` (crate::config::builtin::MODELS); `None`
/// for a file path; an unknown built-in name is an error listing the known ones.
pub fn model_text(path: &str) -> Result<Option<&'static str>, String> {
    use crate::config::builtin;
    if path.starts_with(builtin::PREFIX) {
        builtin::model(path).map(Some).ok_or_else(|| {
            format!("no built-in model named {path:?} (built-in: {})", builtin::model_names())
        })
    } else {
        Ok(None)
    }
}

/// MuJoCo's message for a model that does not load, from `mj_loadXML` itself with a
/// [`MODEL_ERROR_BUF_LEN`] buffer; `None` if it loads after all or gives no message.
fn full_load_error(path: &str) -> Option<String> {
    use mujoco_rs::mujoco_c::{mj_deleteModel, mj_loadXML};
    use mujoco_rs::wrappers::MjVfs;
    use std::ffi::{CStr, CString, c_char, c_int};
    // The built-in model is loaded from memory through a virtual file, as mujoco-rs does.
    let mut vfs = MjVfs::new();
    let (file, vfs_ptr) = match model_text(path).ok()? {
        None => (CString::new(path).ok()?, std::ptr::null()),
        Some(text) => {
            vfs.add_from_buffer("model.xml", text.as_bytes()).ok()?;
            (CString::new("model.xml").expect("no NUL"), vfs.ffi() as *const _)
        }
    };
    let mut buf: Vec<c_char> = vec![0; MODEL_ERROR_BUF_LEN];
    // SAFETY: `file` is NUL-terminated, `vfs_ptr` is null or points at `vfs` (alive until the
    // end of this function), and MuJoCo writes at most `buf.len()` bytes, NUL-terminated.
    let model = unsafe { mj_loadXML(file.as_ptr(), vfs_ptr, buf.as_mut_ptr(), buf.len() as c_int) };
    if !model.is_null() {
        // SAFETY: a model MuJoCo just allocated and nothing else refers to.
        unsafe { mj_deleteModel(model) };
        return None;
    }
    // SAFETY: zero-initialised and NUL-terminated by MuJoCo (its last byte is never written).
    let msg = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy().trim().to_string();
    (!msg.is_empty()).then_some(msg)
}

/// Moment of inertia of a body about a unit axis given in the body frame (at its CoM).
pub fn inertia_about(m: &MjModel, body: usize, axis_body: Vector3<f64>) -> f64 {
    let q = m.body_iquat()[body];
    let iq = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q[0], q[1], q[2], q[3],
    ));
    let a = iq.inverse() * axis_body;
    let d = m.body_inertia()[body];
    d[0] * a.x * a.x + d[1] * a.y * a.y + d[2] * a.z * a.z
}
