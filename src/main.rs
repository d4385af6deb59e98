//! `door-opt`: the command-line front end.

mod cli;

use std::process::ExitCode;

use clap::Parser;

use cli::args::{Cli, Command};

fn main() -> ExitCode {
    let args = Cli::parse();
    let run = match &args.command {
        Command::Optimize(a) => cli::optimize::run(&args.common, a),
        Command::Grid(a) => cli::grid::run(&args.common, a),
        Command::Singular(a) => cli::singular::run(&args.common, a),
        Command::Reproduce(a) => cli::reproduce::run(&args.common, a),
        Command::Plot(a) => cli::plot::run(a),
    };
    match run {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {:#}", e.error);
            ExitCode::from(e.code)
        }
    }
}
