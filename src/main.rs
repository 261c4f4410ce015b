//! `weatherly` binary: parse the command line, run, map errors to exit code 2.

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

mod cli;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    match cli::run(cli) {
        Ok(code) => code,
        // A reader that closed the pipe (`| head`) wanted no more output; that is not an error
        // of the run (any file output was already written atomically).
        Err(e)
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe) =>
        {
            ExitCode::SUCCESS
        }
        // Messages echo file names and values from the user; their control characters (an
        // escape sequence in a ship name) are printed escaped, never obeyed by the terminal.
        // Written, not `eprintln!`ed: a reader that closed stderr (`2>&1 | head -1`) loses the
        // message, and the exit code still says what happened (eprintln! panicked).
        Err(e) => {
            let _ = writeln!(
                std::io::stderr(),
                "error: {}",
                weatherly::config::display::printable_lines(&message(&e))
            );
            ExitCode::from(2)
        }
    }
}

/// The error and its causes on one line, `: `-separated, each cause once: most errors already
/// print their cause (`cannot read `f`: Permission denied`), and printing the chain after it
/// would repeat it.
fn message(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.ends_with(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::message;

    #[test]
    fn a_cause_that_its_error_already_prints_is_not_repeated() {
        let io = std::io::Error::other("No space left on device");
        #[derive(Debug, thiserror::Error)]
        #[error("cannot write `x`: {source}")]
        struct Printed {
            source: std::io::Error,
        }
        let e = anyhow::Error::new(Printed { source: io });
        assert_eq!(message(&e), "cannot write `x`: No space left on device");
        // A context that does not print its cause keeps it.
        let e = anyhow::Error::new(std::io::Error::other("Read-only file system"))
            .context("writing `out/verdict.json`");
        assert_eq!(
            message(&e),
            "writing `out/verdict.json`: Read-only file system"
        );
    }
}
