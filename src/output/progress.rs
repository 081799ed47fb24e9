//! The progress bar a person sees on a terminal (never in pipes or JSON output).

/// A progress bar on stderr, or `None` when not wanted or stderr is not a terminal.
pub fn progress_bar(len: u64, unit: &str, wanted: bool) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !wanted || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(len);
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:40.cyan/blue}} {{pos}}/{{len}} {unit} ({{per_sec}}, ETA {{eta}})"
    ))
    .expect("valid template");
    bar.set_style(style);
    Some(bar)
}
