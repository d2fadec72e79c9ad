//! `splice`: the Splice command line.

use clap::{Parser, Subcommand};

/// Every command's `println!` goes through [`io::print_stdout`]: a reader that closes the pipe
/// early (`splice learn … | head`) ends the program quietly instead of panicking, and any other
/// failure to write is one error line. Defined before the modules so that it shadows std's.
macro_rules! println {
    () => {
        $crate::io::print_stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::io::print_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` that never panics: a closed standard error loses the message, nothing more.
macro_rules! eprintln {
    ($($arg:tt)*) => {
        $crate::io::print_stderr(format_args!("{}\n", format_args!($($arg)*)))
    };
}

mod demo_cmd;
mod evaluate_cmd;
mod fk_cmd;
mod gp_cmd;
mod hetero_cmd;
mod hybrid_cmd;
mod io;
mod lfd_cmd;
mod plan_cmd;
mod report;

/// Teach a robot arm a skill from demonstrations and reproduce it in new scenes.
#[derive(Debug, Parser)]
#[command(name = "splice", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The whole method on synthetic data: demonstrations, skill, a new scene with an unknown
    /// obstacle, GP-only and hybrid reproductions compared, the report written.
    Demo(demo_cmd::DemoArgs),
    /// Solve a planning problem (JSON) with RRT-Connect.
    Plan(plan_cmd::PlanArgs),
    /// Forward kinematics: tool pose (and with --frames every link frame) at a configuration.
    Fk(fk_cmd::FkArgs),
    /// Write synthetic demonstrations (CSV + `.objects.json` sidecars).
    Demos(lfd_cmd::DemosArgs),
    /// Learn a skill from demonstration files.
    Learn(lfd_cmd::LearnArgs),
    /// Reproduce a skill in a scene and write the trajectory.
    Reproduce(lfd_cmd::ReproduceArgs),
    /// Success rates over random scenes: GP only, hybrid and plan only, judged independently.
    Evaluate(evaluate_cmd::EvaluateArgs),
    /// Gaussian-process regression on a CSV file.
    #[command(subcommand)]
    Gp(gp_cmd::GpCommand),
}

fn main() -> std::process::ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help and --version (stdout, status 0), and the help shown for a bare `splice gp`.
        Err(e)
            if !e.use_stderr()
                || e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand =>
        {
            e.exit()
        }
        Err(e) => {
            eprintln!("{}", io::one_line(&e.render().to_string()));
            return std::process::ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    let result: anyhow::Result<()> = match cli.command {
        Command::Demo(args) => demo_cmd::run(&args),
        Command::Plan(args) => plan_cmd::run(&args),
        Command::Fk(args) => fk_cmd::run(&args),
        Command::Gp(cmd) => gp_cmd::run(&cmd),
        Command::Demos(args) => lfd_cmd::run_demos(&args),
        Command::Learn(args) => lfd_cmd::run_learn(&args),
        Command::Reproduce(args) => lfd_cmd::run_reproduce(&args),
        Command::Evaluate(args) => evaluate_cmd::run(&args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // A plan with no solution within its budget: a result (already printed), not an error.
        Err(err) if err.is::<plan_cmd::Unsolved>() => {
            eprintln!("{err}");
            std::process::ExitCode::from(plan_cmd::EXIT_UNSOLVED)
        }
        Err(err) => {
            eprintln!("error: {}", io::error_line(&err));
            std::process::ExitCode::FAILURE
        }
    }
}
