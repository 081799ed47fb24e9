//! `rig`: the command line ([`gyro_rig::cli`]) with the rig's own instruments.

fn main() -> std::process::ExitCode {
    gyro_rig::cli::main()
}
