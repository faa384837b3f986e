//! `flexarm`: the native command line over the same engine as the page.
//! Subcommands and their contracts are in docs/interfaces.md.

#[cfg(not(target_arch = "wasm32"))]
mod cli {
    use clap::{Parser, Subcommand};

    #[derive(Parser)]
    #[command(
        name = "flexarm",
        version,
        about = "FlexArm Lab: flexible manipulator simulation, identification and validation"
    )]
    struct Cli {
        #[command(subcommand)]
        command: Command,
    }

    #[derive(Subcommand)]
    enum Command {
        /// Simulate the arm with the FD method; CSV to --out or stdout.
        Simulate(super::simulate::SimulateArgs),
        /// Analytic natural frequencies (Hz) as JSON.
        Modes(super::modes::ModesArgs),
        /// Identify a model from a CSV data set; JSON report.
        Identify(super::identify::IdentifyArgs),
        /// Closed-loop hub-angle control test-bed; CSV and JSON figures.
        Control(super::control::ControlArgs),
        /// Analytic and FD-measured modes against one parameter; JSON.
        Sweep(super::sweep::SweepArgs),
        /// Prepare a data file by a recipe (detrend, filter, decimate, delay); CSV.
        Prepare(super::prepare::PrepareArgs),
        /// Validate a model file on new data (its recipe applied); JSON report.
        Validate(super::validate::ValidateArgs),
    }

    pub fn main() -> std::process::ExitCode {
        let cli = Cli::parse();
        let result = match cli.command {
            Command::Simulate(a) => super::simulate::run(a),
            Command::Modes(a) => super::modes::run(a),
            Command::Identify(a) => super::identify::run(a),
            Command::Control(a) => super::control::run(a),
            Command::Sweep(a) => super::sweep::run(a),
            Command::Prepare(a) => super::prepare::run(a),
            Command::Validate(a) => super::validate::run(a),
        };
        match result {
            Ok(()) => std::process::ExitCode::SUCCESS,
            Err(message) => {
                eprintln!("flexarm: {message}");
                std::process::ExitCode::from(2)
            }
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod args;
#[cfg(not(target_arch = "wasm32"))]
mod control;
#[cfg(not(target_arch = "wasm32"))]
mod identify;
#[cfg(not(target_arch = "wasm32"))]
mod modes;
#[cfg(not(target_arch = "wasm32"))]
mod prepare;
#[cfg(not(target_arch = "wasm32"))]
mod simulate;
#[cfg(not(target_arch = "wasm32"))]
mod sweep;
#[cfg(not(target_arch = "wasm32"))]
mod validate;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
