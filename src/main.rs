//! The `driveline` command-line tool.

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    // `driveline ... | head` closes the pipe early: end quietly, as a shell tool should,
    // instead of reporting a panic from inside `println!`.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if info
            .payload_as_str()
            .is_some_and(|m| m.contains("Broken pipe"))
        {
            std::process::exit(141);
        }
        default_hook(info)
    }));
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
