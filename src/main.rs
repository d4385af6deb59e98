//! `door-opt`: the command-line front end.

mod cli;

use std::process::ExitCode;

use clap::Parser;

use cli::args::{Cli, Command};
use cli::common::{check_output_dir, refuse_options};

fn main() -> ExitCode {
    let args = Cli::parse();
    let c = &args.common;
    let run = match &args.command {
        Command::Optimize(a) => cli::optimize::run(c, a),
        Command::Grid(a) => cli::grid::run(c, a),
        Command::Singular(a) => cli::singular::run(c, a),
        Command::Reproduce(a) => refuse_options(c, "reproduce", true, true, false)
            .and_then(|()| check_output_dir(&a.out, "out"))
            .and_then(|()| cli::reproduce::run(c, a)),
        Command::Plot(a) => refuse_options(c, "plot", true, true, true)
            .and_then(|()| check_output_dir(&a.out, "out"))
            .and_then(|()| cli::plot::run(a)),
    };
    match run {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {:#}", e.error);
            ExitCode::from(e.code)
        }
    }
}
