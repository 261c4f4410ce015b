//! `weatherly` binary: parse the command line, run, map errors to exit code 2.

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
        Err(e) => {
            eprintln!(
                "error: {}",
                weatherly::config::display::printable_lines(&format!("{e:#}"))
            );
            ExitCode::from(2)
        }
    }
}
