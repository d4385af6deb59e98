//! `door-opt`: the command-line front end.

mod cli;

use std::process::ExitCode;

use clap::Parser;

use cli::args::{Cli, Command};
use cli::common::refuse_options;
use cli::outputs::check_output_tree;

fn main() -> ExitCode {
    quiet_on_closed_pipe();
    let args = match Cli::try_parse() {
        Ok(args) => args,
        Err(e) => return parse_failure(e),
    };
    let c = &args.common;
    let run = match &args.command {
        Command::Optimize(a) => cli::optimize::run(c, a),
        Command::Grid(a) => cli::grid::run(c, a),
        Command::Singular(a) => cli::singular::run(c, a),
        Command::Reproduce(a) => refuse_options(c, "reproduce", true, true, false)
            .and_then(|()| check_output_tree(&a.out, "out"))
            .and_then(|()| cli::reproduce::run(c, a)),
        Command::Plot(a) => refuse_options(c, "plot", true, true, true)
            .and_then(|()| check_output_tree(&a.out, "out"))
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

/// clap's error, or, where the shell split a pair of numbers in two
/// (`--base -0.9 -0.9`), how to write it as one value; exit 2 either way.
fn parse_failure(e: clap::Error) -> ExitCode {
    let args: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    if e.kind() == clap::error::ErrorKind::UnknownArgument {
        if let Some(hint) = cli::split_values::hint(&args) {
            eprintln!("error: {hint}");
            return ExitCode::from(2);
        }
    }
    e.exit()
}

/// Rust ignores SIGPIPE, so a write to a closed pipe (`door-opt … | head`)
/// is an error that `println!` turns into a panic. With the default action
/// back, the run ends there quietly, as cat or grep do: killed by SIGPIPE,
/// which a shell reports as exit status 141.
fn quiet_on_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: called first in main, before any other thread exists; sets
    // a standard disposition and installs no handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
