//! `deforma`: run, inspect, study, benchmark and export the deforma simulations.

mod bench;
mod error;
mod export;
mod load;
mod output;
mod progress;
mod render;
mod run;
mod study;
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use deforma::scene::Scene;

use error::Failure;
use load::load_scene;

/// Mass–spring nets and ocean waves, fast.
#[derive(Parser, Debug)]
#[command(name = "deforma", version, about, long_about = None)]
struct Cli {
    /// Draw no progress bar (bars are drawn on stderr only when it is a terminal, and only for
    /// work that lasts over a second).
    #[arg(long, short = 'q', global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List the built-in scenes.
    Scenes,
    /// Print a scene's full TOML (a built-in name or a file), with any --set applied.
    Show {
        /// Built-in scene name or path to a TOML file.
        scene: String,
        /// Override a key: --set net.layout=shear (VALUE is TOML; a bare word is a string).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// List every scene key with its unit and default.
    Keys,
    /// Run a scene and print what happened.
    Run(run::RunArgs),
    /// Sweep one parameter of a scene: a run per value, in parallel, a row each.
    #[command(after_help = study::help())]
    Study(study::StudyArgs),
    /// Time the net's step for each layout and size (the report's cost tables).
    Bench(bench::BenchArgs),
    /// Open the interactive viewer on a scene (needs the deforma-viewer binary).
    View(view::ViewArgs),
    /// Serve the web viewer (built by scripts/build-web.sh) on 127.0.0.1.
    Serve(view::ServeArgs),
}

/// Catches SIGINT, SIGTERM and SIGHUP on a thread of their own: the output not yet moved into
/// place is removed and an ffmpeg child stopped (`output::abort`), then the process exits with
/// 128 + the signal's number, as a shell reports a process a signal ended.
fn watch_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            let name = match sig {
                SIGINT => "SIGINT",
                SIGTERM => "SIGTERM",
                _ => "SIGHUP",
            };
            // The bars on screen are left as they stand, their lines ended, so the message
            // below starts on a line of its own.
            progress::interrupt();
            output::abort(name, 128 + sig);
        }
    });
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    progress::set_quiet(cli.quiet);
    if !matches!(cli.command, Command::View(_)) {
        watch_signals();
    }
    let result = match cli.command {
        Command::Scenes => {
            for name in Scene::builtin_names() {
                let s = Scene::builtin(name).expect("built-in scenes are valid");
                let what = match s.kind() {
                    deforma::scene::SceneKind::Goal => "goal net",
                    deforma::scene::SceneKind::Sea => "sea",
                };
                println!("{name:<18} {what}");
            }
            Ok(())
        }
        Command::Show { scene, set } => {
            load_scene(&scene, &set).map(|s| print!("{}", s.to_toml_string()))
        }
        Command::Keys => {
            for k in deforma::scene::keys() {
                println!("{:<30} {}", k.key, k.describe());
            }
            Ok(())
        }
        Command::Run(args) => run::run(&args),
        Command::Study(args) => study::study(&args),
        Command::Bench(args) => bench::bench(&args),
        Command::View(args) => view::view(&args),
        Command::Serve(args) => view::serve(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Runtime(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}
