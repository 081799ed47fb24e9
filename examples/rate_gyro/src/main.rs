//! `rate-gyro`: the rig's whole command line with the turn indicator's rate gyro registered
//! beside the rig's own instruments (docs/instruments.md).

fn main() -> std::process::ExitCode {
    gyro_rig::cli::main_with(&[&rate_gyro::RateGyro])
}
