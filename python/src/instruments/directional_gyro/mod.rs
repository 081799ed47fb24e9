//! The directional gyro in Python: its correction law in its own terms.

mod law;

pub use law::OWN_LAW;
