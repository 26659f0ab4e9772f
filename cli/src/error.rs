//! The CLI's error type and exit codes.

use std::io::Write;

/// Why a command did not succeed. Each variant's message is one line naming the bad value,
/// file or dataset.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad arguments or bad input data: exit code 2.
    #[error("{0}")]
    Input(String),
    /// A check the command performs did not pass: exit code 1.
    #[error("{0}")]
    CheckFailed(String),
    /// The command itself failed (a run whose time step collapsed, a particle that became
    /// unphysical), not because of its input: exit code 3.
    #[error("{0}")]
    Internal(String),
    /// Writing the output failed: exit code 3.
    #[error("cannot write output: {0}")]
    Io(#[from] std::io::Error),
}

impl CliError {
    /// The process exit code for this error: 1 a failed check, 2 invalid input, 3 an I/O or
    /// internal failure (the one mapping; see the crate documentation).
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::CheckFailed(_) => 1,
            CliError::Input(_) => 2,
            CliError::Internal(_) | CliError::Io(_) => 3,
        }
    }

    /// A bad-input error from anything printable.
    pub fn input(msg: impl std::fmt::Display) -> Self {
        CliError::Input(msg.to_string())
    }
}

/// Prints a clap parse result: help and version go to `out` with code 0; errors become one
/// `error: …` line on `err` with code 2.
pub(crate) fn report_clap(e: clap::Error, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = write!(out, "{}", e.render());
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand { 2 } else { 0 }
        }
        _ => {
            // clap's message is several lines (the error, then usage); keep the error, and for
            // a missing argument the indented lines that name it.
            let text = e.render().to_string();
            let mut lines = text.lines().filter(|l| !l.trim().is_empty());
            let first = lines.next().unwrap_or("invalid arguments").trim_start_matches("error: ").to_string();
            let line = if e.kind() == ErrorKind::MissingRequiredArgument {
                let names: Vec<&str> = lines.take_while(|l| l.starts_with("  ")).map(str::trim).collect();
                format!("{} {}", first.trim_end_matches(':'), names.join(", "))
            } else {
                first
            };
            let _ = writeln!(err, "error: {line}");
            2
        }
    }
}
