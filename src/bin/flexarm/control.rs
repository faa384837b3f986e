//! `flexarm control` (placeholder: being written).

/// Options of `flexarm control`.
#[derive(clap::Args)]
pub struct ControlArgs {}

/// Runs `flexarm control`.
pub fn run(_args: ControlArgs) -> Result<(), String> {
    Err("'control' is not built yet".into())
}
