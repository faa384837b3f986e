//! Helpers the integration modules share: running the `flexarm` binary,
//! an independent pole check of an ARX model, a seeded GA configuration.

use flexarm::engine::ga::{ArxGaConfig, GaConfig};
use std::process::Command;

/// Runs `flexarm` with `args`: (success, stdout, stderr).
pub fn flexarm(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexarm"))
        .args(args)
        .output()
        .expect("run flexarm");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// [`flexarm`] with the arguments of one line, split at whitespace
/// ("sweep --param payload --steps 4").
pub fn flexarm_line(line: &str) -> (bool, String, String) {
    flexarm(&line.split_whitespace().collect::<Vec<_>>())
}

/// Largest pole modulus of `z^n - a_1 z^{n-1} - … - a_n`, by the companion
/// matrix's eigenvalues (nalgebra): independent of the engine's own root
/// finder.
pub fn max_pole(a: &[f64]) -> f64 {
    let n = a.len();
    let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
    for (j, &v) in a.iter().enumerate() {
        m[(0, j)] = v;
    }
    for i in 1..n {
        m[(i, i - 1)] = 1.0;
    }
    m.complex_eigenvalues()
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max)
}

/// The default GA ARX fit of `order` with the GA seeded by `seed`.
pub fn seeded(seed: u64, order: usize) -> ArxGaConfig {
    ArxGaConfig {
        ga: GaConfig {
            seed,
            ..GaConfig::default()
        },
        order,
        ..ArxGaConfig::default()
    }
}
