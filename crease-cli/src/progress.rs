//! Progress reporting on stderr: a bar when stderr is a terminal, plain lines with `--verbose`.

use std::io::IsTerminal;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(dead_code)]
pub enum Mode {
    /// Nothing.
    Quiet,
    /// Plain lines on stderr.
    Lines,
    /// An indicatif bar on stderr.
    Bar,
}

/// Chooses the mode from the flags and whether stderr is a terminal.
#[allow(dead_code)]
pub fn mode(quiet: bool, verbose: bool) -> Mode {
    if quiet {
        Mode::Quiet
    } else if std::io::stderr().is_terminal() {
        Mode::Bar
    } else if verbose {
        Mode::Lines
    } else {
        Mode::Quiet
    }
}

/// A progress bar or line printer over `len` units.
#[allow(dead_code)]
pub fn bar(mode: Mode, len: u64, template: &str) -> Option<indicatif::ProgressBar> {
    match mode {
        Mode::Bar => {
            let pb = indicatif::ProgressBar::new(len);
            pb.set_style(
                indicatif::ProgressStyle::with_template(template)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            Some(pb)
        }
        _ => None,
    }
}
