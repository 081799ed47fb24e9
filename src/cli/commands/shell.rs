//! `rig completions SHELL` and `rig man`: generated from the command line's definitions.

use crate::base::error::RigError;
use crate::cli::definition::{Cli, Command};

/// `rig completions SHELL` and `rig man`: generated from the definitions above.
pub fn shell_integration(command: Command) -> Result<i32, RigError> {
    use clap::CommandFactory;
    use std::io::Write;
    let io = |what: &str, e: std::io::Error| RigError::other(format!("{what}: {e}"));
    let mut text = Vec::new();
    match command {
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "rig", &mut text)
        }
        Command::Man { out_dir: None } => text = whole_manual().map_err(|e| io("man", e))?,
        Command::Man { out_dir: Some(dir) } => {
            std::fs::create_dir_all(&dir).map_err(|e| io(&dir.display().to_string(), e))?;
            clap_mangen::generate_to(Cli::command(), &dir)
                .map_err(|e| io(&dir.display().to_string(), e))?;
        }
        _ => unreachable!("only completions and man"),
    }
    // A reader that stops early (`rig man | head`) is not an error.
    match std::io::stdout().write_all(&text) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(io("stdout", e)),
        _ => Ok(0),
    }
}

/// `rig(1)` as one page that stands alone: the command's own sections, then one section per
/// subcommand (and `rig sweep merge`) with its synopsis, description and options, so that
/// `rig man > rig.1` is the whole manual (`rig man --out-dir` writes a page per subcommand).
fn whole_manual() -> Result<Vec<u8>, std::io::Error> {
    use clap::CommandFactory;
    let mut cmd = Cli::command().disable_help_subcommand(true);
    cmd.build();
    let man = clap_mangen::Man::new(cmd.clone());
    let mut text = Vec::new();
    man.render_title(&mut text)?;
    man.render_name_section(&mut text)?;
    man.render_synopsis_section(&mut text)?;
    man.render_description_section(&mut text)?;
    man.render_options_section(&mut text)?;
    fn part(sub: &clap::Command, text: &mut Vec<u8>) -> Result<(), std::io::Error> {
        let name = sub.get_bin_name().unwrap_or(sub.get_name()).to_string();
        let m = clap_mangen::Man::new(sub.clone());
        let mut body = Vec::new();
        m.render_synopsis_section(&mut body)?;
        m.render_description_section(&mut body)?;
        m.render_options_section(&mut body)?;
        // The subcommand's sections become subsections of its own section.
        let body = String::from_utf8_lossy(&body).replace(".SH ", ".SS ");
        text.extend(format!(".SH \"{}\"\n", name.to_uppercase()).into_bytes());
        text.extend(body.into_bytes());
        for inner in sub.get_subcommands().filter(|c| !c.is_hide_set()) {
            part(inner, text)?;
        }
        Ok(())
    }
    for sub in cmd.get_subcommands().filter(|c| !c.is_hide_set()) {
        part(sub, &mut text)?;
    }
    man.render_version_section(&mut text)?;
    Ok(text)
}
