//! `takeoff`: explain a long-jump take-off from its force-plate record.
//!
//! The binary parses arguments, reads and writes files, draws, and reports;
//! the physics lives in `takeoff-model`, the fitting in `takeoff-fit`, the
//! file formats in `takeoff-io`.
//!
//! Exit codes: 0 done; 1 the work failed (a fit, a batch with failed jumps);
//! 2 bad input or usage (the message says what to fix); 3 fitted, but the fit
//! did not converge.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => code.into(),
        Err(err) => {
            eprintln!("error: {err}");
            for cause in err.chain().skip(1) {
                eprintln!("  because: {cause}");
            }
            if let Some(hint) = cli::hint(&err) {
                eprintln!("  hint: {hint}");
            }
            cli::Status::BadInput.into()
        }
    }
}
