//! `splice`: the Splice command line.

use clap::{Parser, Subcommand};

mod gp_cmd;
mod hetero_cmd;

/// Teach a robot arm a skill from demonstrations and reproduce it in new scenes.
#[derive(Debug, Parser)]
#[command(name = "splice", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Gaussian-process regression on a CSV file.
    #[command(subcommand)]
    Gp(gp_cmd::GpCommand),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result: anyhow::Result<()> = match cli.command {
        Command::Gp(cmd) => gp_cmd::run(&cmd),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
