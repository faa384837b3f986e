//! Issue 29: the default MLP must beat least squares on arms other than
//! the default one. Five arms drawn (seeded) from the Simulation form's
//! ranges, each simulated with the defaults otherwise (composite PRBS,
//! 5 s, T ≈ 5 ms); end acceleration, ny = nu = 12, the first half
//! estimating: the default MLP's test-half free run at most 0.6× the
//! least-squares ARX of the same lags on at least four, and never worse.
//!
//! The draw: the arm fields a rig builder changes (length, width,
//! thickness, hub inertia, payload), uniform within sub-ranges of the
//! form's around the Sheffield rig, aluminium and no damping as the form's
//! defaults. Not the form's whole ranges: most of those arms have no mode
//! below the Nyquist frequency of the default sample period, or cost more
//! FD steps than a run may (a 5 cm, 5 cm thick beam), which says nothing
//! about the networks.
//!
//! Numeric-heavy: ignored in debug builds, run by scripts/test under
//! `--profile heavy-test`.

use flexarm::engine::ident::arx::fit_least_squares;
use flexarm::engine::ident::train::{MlpConfig, MlpFit};
use flexarm::engine::model::Lags;
use flexarm::engine::sim::arm::ArmParams;
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;
use flexarm::engine::validation::evaluate;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The sub-ranges of the draw (SI units), each inside the form's range.
const LENGTH: (f64, f64) = (0.5, 1.5);
const WIDTH: (f64, f64) = (0.01, 0.04);
const THICKNESS: (f64, f64) = (0.002, 0.005);
const HUB_INERTIA: (f64, f64) = (2e-4, 2e-3);
const PAYLOAD: (f64, f64) = (0.0, 0.2);

/// The `k`-th arm of the seeded draw.
pub fn random_arm(rng: &mut Xoshiro256PlusPlus) -> ArmParams {
    let mut draw = |(lo, hi): (f64, f64)| rng.random_range(lo..hi);
    ArmParams {
        length: draw(LENGTH),
        width: draw(WIDTH),
        thickness: draw(THICKNESS),
        hub_inertia: draw(HUB_INERTIA),
        payload: draw(PAYLOAD),
        ..ArmParams::sheffield()
    }
}

/// The five arms of the test (seed 29, the number).
pub fn five_arms() -> Vec<ArmParams> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(29);
    (0..5).map(|_| random_arm(&mut rng)).collect()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "numeric-heavy: cargo test --release")]
fn default_mlp_beats_least_squares_on_five_random_arms() {
    let lags = Lags::new(12, 12, 1);
    let mut ratios = Vec::new();
    for (k, arm) in five_arms().into_iter().enumerate() {
        let setup = Setup {
            arm,
            ..Setup::default()
        };
        let d = simulate(&setup).expect("the drawn arm simulates").data;
        let u = d.column("torque").unwrap();
        let y = d.column("end_acceleration").unwrap();
        let split = u.len() / 2;
        let ls = fit_least_squares(u, y, lags, 0..split).expect("LS fits");
        let ls_rrse = evaluate(&ls, u, y, split, 20).test.mpo.rrse;
        let cfg = MlpConfig {
            lags,
            ..MlpConfig::default()
        };
        let mut fit = MlpFit::new(u, y, &cfg, 0..split).expect("training starts");
        fit.run();
        let ev = evaluate(fit.model().expect("finished"), u, y, split, 20);
        let ratio = ev.test.mpo.rrse / ls_rrse;
        // The command that simulates the same arm (`{}` prints the
        // shortest text that parses back to the same f64).
        eprintln!(
            "arm {k}: flexarm simulate --length {} --width {} --thickness {} \
             --hub-inertia {} --payload {}\n  LS {ls_rrse:.5}, MLP {:.5}, ratio {ratio:.3}; {}",
            arm.length,
            arm.width,
            arm.thickness,
            arm.hub_inertia,
            arm.payload,
            ev.test.mpo.rrse,
            fit.winner().unwrap().describe()
        );
        assert!(!ev.mpo_diverged, "arm {k}: the MLP's free run diverged");
        ratios.push(ratio);
    }
    // Every arm is reported before the verdict.
    let worst = ratios.iter().cloned().fold(0.0, f64::max);
    let wins = ratios.iter().filter(|&&r| r <= 0.6).count();
    assert!(
        worst <= 1.0,
        "MLP / LS ratios {ratios:?}: one is worse than LS"
    );
    assert!(
        wins >= 4,
        "MLP / LS ratios {ratios:?}: ≤ 0.6 on {wins} of 5 arms"
    );
}
