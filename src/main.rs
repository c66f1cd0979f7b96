//! `takeoff`: explain a long-jump take-off from its force-plate record.
//!
//! The binary parses arguments, reads and writes files, draws, and reports;
//! the physics lives in `takeoff-model`, the fitting in `takeoff-fit`, the
//! file formats in `takeoff-io`.
//!
//! Exit codes: 0 done (also when standard output was closed by its reader,
//! `takeoff … | head`); 1 the work failed (a fit that produced nothing, a
//! batch with failed jumps, an output that could not be written: a full disk,
//! a folder that cannot be created); 2 bad input or usage (the message says
//! what to fix); 3 fitted, but the fit did not converge.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => {
            cli::explain_status(code);
            code.into()
        }
        Err(err) => {
            if err.chain().any(|c| c.is::<cli::ClosedPipe>()) {
                return cli::Status::Ok.into();
            }
            for line in cli::error_lines(&err) {
                cli::print_err(line);
            }
            cli::status_of_error(&err).into()
        }
    }
}
