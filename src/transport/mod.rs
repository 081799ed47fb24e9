//! What crosses to a law from outside the rig, for every instrument alike: the lock-step wire
//! format ([`wire`]: the shared frames, and an instrument's own passed on to its dialect), the
//! client's connection ([`link`]), the exchange a lock-step law is made of ([`lockstep`]) with
//! its real-time pacing ([`realtime`]), and what every FMU's description shares ([`fmi`]). No
//! instrument's frames or variables are here: an instrument's own dialect is in its folder
//! (`crate::instrument::dialect`), a controller interface's in `crate::outside`.

pub mod fmi;
pub mod link;
pub mod lockstep;
pub mod realtime;
pub mod wire;
