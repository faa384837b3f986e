//! Modes found: what a linear model says about the arm, set against the
//! physics. Each model's poles become modes (`core::modes`: Hz, damping,
//! the rigid body); on simulated data they are matched to the arm's modes
//! as the data show them: the FD scheme's own modes (`sim::arm::
//! scheme_modes`, what a perfect identification returns), folded to where
//! the sample period puts them, beside the analytic ones.
//!
//! Rows are the physical modes whose FD frequency is below the sampling
//! frequency `1/T` (above it the anti-alias filter leaves at least 50 dB
//! of attenuation, docs/physics.md §4); a mode between the Nyquist
//! frequency `1/(2T)` and `1/T` appears at its alias `1/T - f` and is
//! marked so. Matching is greedy on the relative frequency distance,
//! nearest first, each model pair and row used once, within
//! [`MATCH_TOLERANCE`]; a model's pairs left over (the anti-alias filter's,
//! spurious ones) and its real poles other than the rigid body are its
//! unexplained poles. Without physics (measured data) the rows are the
//! first model's pairs and the other models are matched to them.
//!
//! Frequency errors are relative to the row's FD frequency as seen at `T`
//! (the ideal), and to the analytic frequency; damping errors are absolute
//! (the arm's ζ is 0 without structural damping, where a ratio means
//! nothing).

use serde::{Deserialize, Serialize};

use super::metrics::f64_or_nan;
use crate::engine::core::modes::{Mode, PoleModes, alias_hz, pole_modes};
use crate::engine::ident::arx::ArxModel;
use crate::engine::sim::arm::{ArmParams, FdError, natural_frequencies, scheme_modes};

/// Largest relative frequency distance at which a model pair is taken for
/// a physical mode (10 %).
pub const MATCH_TOLERANCE: f64 = 0.10;

/// The modes of an ARX model identified at sample period `dt` (s) on a
/// record of `samples` samples: poles within the record's frequency
/// resolution `1/(N·T)` of `z = 1` are the rigid body.
pub fn arx_modes(model: &ArxModel, dt: f64, samples: usize) -> PoleModes {
    pole_modes(&model.poles(), dt, rigid_below_hz(dt, samples))
}

/// `1/(N·T)`, the lowest frequency a record of `N` samples resolves.
pub fn rigid_below_hz(dt: f64, samples: usize) -> f64 {
    1.0 / (dt * samples.max(1) as f64)
}

/// One entry of the report's `modes`: a complex pair, or the rigid body
/// (frequency 0, damping `null`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeEntry {
    /// Natural frequency, Hz.
    #[serde(deserialize_with = "f64_or_nan")]
    pub frequency_hz: f64,
    /// Damping ratio (`null` for the rigid body).
    #[serde(deserialize_with = "f64_or_nan")]
    pub damping: f64,
    /// "rigid body" or "pair".
    pub kind: String,
    /// Poles it stands for (2 for a pair; 1 or 2 for the rigid body).
    pub poles: usize,
}

/// The report's list: the rigid body first (if any), then the pairs,
/// ascending in frequency.
pub fn mode_entries(m: &PoleModes) -> Vec<ModeEntry> {
    let rigid = (m.rigid_poles > 0).then(|| ModeEntry {
        frequency_hz: 0.0,
        damping: f64::NAN,
        kind: "rigid body".to_string(),
        poles: m.rigid_poles,
    });
    rigid
        .into_iter()
        .chain(m.pairs.iter().map(|p| ModeEntry {
            frequency_hz: p.frequency_hz,
            damping: p.damping,
            kind: "pair".to_string(),
            poles: 2,
        }))
        .collect()
}

/// The arm's modes for the table: analytic and the FD scheme's, as many as
/// the scheme has below `1/T`.
#[derive(Clone, Debug, PartialEq)]
pub struct Physics {
    /// Analytic natural frequencies, Hz.
    pub analytic_hz: Vec<f64>,
    /// The FD scheme's modes (same count).
    pub scheme: Vec<Mode>,
}

/// The physics of a run of `arm` at `segments`, `stability`, sampled every
/// `dt` s.
pub fn physics(
    arm: &ArmParams,
    segments: usize,
    stability: f64,
    dt: f64,
) -> Result<Physics, FdError> {
    let scheme: Vec<Mode> = scheme_modes(arm, segments, stability)?
        .pairs
        .into_iter()
        .take_while(|m| m.frequency_hz < 1.0 / dt)
        .collect();
    let analytic_hz = natural_frequencies(arm, scheme.len());
    Ok(Physics {
        analytic_hz,
        scheme,
    })
}

/// A model's mode matched to a row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Matched {
    /// The model's mode.
    pub mode: Mode,
    /// `(f - f_row)/f_row` against the row's frequency as sampled (the FD
    /// mode's, or the first model's without physics).
    pub error: f64,
    /// `(f - f_analytic)/f_analytic` as sampled (`None` without physics).
    pub error_analytic: Option<f64>,
}

/// One row: a physical mode (or, without physics, a mode of the first model).
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Mode number, 1-based.
    pub number: usize,
    /// Analytic frequency, Hz (simulated data only).
    pub analytic_hz: Option<f64>,
    /// The FD scheme's mode (simulated data only).
    pub scheme: Option<Mode>,
    /// Where the mode appears at the sample period, Hz.
    pub seen_hz: f64,
    /// True when the mode lies above the Nyquist frequency (`seen_hz` is
    /// its alias).
    pub aliased: bool,
    /// Per model, its matched mode.
    pub models: Vec<Option<Matched>>,
}

/// Per model, what no row explains.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Unexplained {
    /// Complex pairs matched to no row.
    pub pairs: Vec<Mode>,
    /// Real poles other than the rigid body.
    pub real: Vec<f64>,
    /// Rigid-body poles (explained: the arm turns freely).
    pub rigid_poles: usize,
}

/// The "Modes found" table.
#[derive(Clone, Debug, PartialEq)]
pub struct ModesTable {
    /// Sample period, s.
    pub sample_period: f64,
    /// Rows, ascending in mode number.
    pub rows: Vec<Row>,
    /// Per model (in the order given), its unexplained poles.
    pub unexplained: Vec<Unexplained>,
}

/// Builds the table of `models` (their [`arx_modes`]) at sample period `dt`,
/// with `physics` for simulated data.
pub fn modes_table(physics: Option<&Physics>, models: &[PoleModes], dt: f64) -> ModesTable {
    let nyquist = 0.5 / dt;
    let mut rows: Vec<Row> = match physics {
        Some(p) => p
            .scheme
            .iter()
            .enumerate()
            .map(|(i, m)| Row {
                number: i + 1,
                analytic_hz: p.analytic_hz.get(i).copied(),
                scheme: Some(*m),
                seen_hz: alias_hz(m.frequency_hz, dt),
                aliased: m.frequency_hz > nyquist,
                models: vec![None; models.len()],
            })
            .collect(),
        None => models.first().map_or_else(Vec::new, |m| {
            m.pairs
                .iter()
                .enumerate()
                .map(|(i, p)| Row {
                    number: i + 1,
                    analytic_hz: None,
                    scheme: None,
                    seen_hz: p.frequency_hz,
                    aliased: false,
                    models: vec![None; models.len()],
                })
                .collect()
        }),
    };
    let mut unexplained = Vec::with_capacity(models.len());
    for (k, m) in models.iter().enumerate() {
        // Every (row, pair) within tolerance, nearest first.
        let mut cand: Vec<(f64, usize, usize)> = Vec::new();
        for (r, row) in rows.iter().enumerate() {
            for (q, p) in m.pairs.iter().enumerate() {
                let d = (p.frequency_hz - row.seen_hz).abs() / row.seen_hz;
                if d <= MATCH_TOLERANCE {
                    cand.push((d, r, q));
                }
            }
        }
        cand.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut used = vec![false; m.pairs.len()];
        for (_, r, q) in cand {
            if used[q] || rows[r].models[k].is_some() {
                continue;
            }
            used[q] = true;
            let row = &rows[r];
            let f = m.pairs[q].frequency_hz;
            let error_analytic = row.analytic_hz.map(|a| {
                let seen = alias_hz(a, dt);
                (f - seen) / seen
            });
            rows[r].models[k] = Some(Matched {
                mode: m.pairs[q],
                error: (f - row.seen_hz) / row.seen_hz,
                error_analytic,
            });
        }
        unexplained.push(Unexplained {
            pairs: m
                .pairs
                .iter()
                .zip(&used)
                .filter(|(_, u)| !**u)
                .map(|(p, _)| *p)
                .collect(),
            real: m.real.clone(),
            rigid_poles: m.rigid_poles,
        });
    }
    ModesTable {
        sample_period: dt,
        rows,
        unexplained,
    }
}

/// The table as text, for `flexarm identify`: one line per row, then each
/// model's unexplained poles. `names` label the model columns.
pub fn table_text(t: &ModesTable, names: &[&str]) -> String {
    let physics = t.rows.iter().any(|r| r.scheme.is_some());
    let against = if physics {
        "errors against the FD scheme's mode as sampled"
    } else {
        "no physics: errors against the first model's mode"
    };
    let mut s = format!(
        "modes found (sample period {:.4} ms, Nyquist {:.2} Hz; {against})\n",
        t.sample_period * 1e3,
        0.5 / t.sample_period
    );
    for row in &t.rows {
        let mut parts = Vec::new();
        let mut physical = Vec::new();
        if let Some(a) = row.analytic_hz {
            physical.push(format!("analytic {a:.3} Hz"));
        }
        if let Some(m) = row.scheme {
            physical.push(format!("FD {:.3} Hz", m.frequency_hz));
        }
        if !physical.is_empty() {
            let mut p = physical.join(", ");
            if row.aliased {
                p.push_str(&format!(
                    " (above Nyquist: appears at {:.3} Hz)",
                    row.seen_hz
                ));
            }
            parts.push(p);
        }
        for (name, m) in names.iter().zip(&row.models) {
            parts.push(match m {
                Some(m) => format!(
                    "{name} {:.3} Hz ({:+.2} %), ζ {:.4}",
                    m.mode.frequency_hz,
                    100.0 * m.error,
                    m.mode.damping
                ),
                None => format!("{name} none"),
            });
        }
        s.push_str(&format!("mode {}: {}\n", row.number, parts.join("; ")));
    }
    for (name, u) in names.iter().zip(&t.unexplained) {
        let pairs: Vec<String> = u
            .pairs
            .iter()
            .map(|p| format!("{:.3} Hz ζ {:.3}", p.frequency_hz, p.damping))
            .collect();
        let real: Vec<String> = u.real.iter().map(|p| format!("{p:.4}")).collect();
        s.push_str(&format!(
            "{name}: rigid body {} pole(s); unexplained pairs: {}; real poles: {}\n",
            u.rigid_poles,
            if pairs.is_empty() {
                "none".to_string()
            } else {
                pairs.join(", ")
            },
            if real.is_empty() {
                "none".to_string()
            } else {
                real.join(", ")
            },
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::core::modes::pole_of_mode;

    fn pm(pairs: &[(f64, f64)], rigid: usize, real: &[f64]) -> PoleModes {
        PoleModes {
            rigid_poles: rigid,
            pairs: pairs
                .iter()
                .map(|&(f, z)| Mode {
                    frequency_hz: f,
                    damping: z,
                })
                .collect(),
            real: real.to_vec(),
        }
    }

    #[test]
    fn pairs_match_nearest_first_and_the_rest_is_unexplained() {
        let physics = Physics {
            analytic_hz: vec![11.85, 32.24, 58.49, 102.6],
            scheme: [11.80, 31.98, 57.34, 98.84]
                .iter()
                .map(|&f| Mode {
                    frequency_hz: f,
                    damping: 0.0,
                })
                .collect(),
        };
        let dt = 0.0051156;
        let model = pm(
            &[(11.81, 0.0), (31.9, 0.001), (57.3, 0.0), (70.0, 0.3)],
            2,
            &[-0.5],
        );
        let t = modes_table(Some(&physics), &[model], dt);
        assert_eq!(t.rows.len(), 4);
        assert!(t.rows[3].aliased && !t.rows[2].aliased);
        assert!((t.rows[3].seen_hz - (1.0 / dt - 98.84)).abs() < 1e-9);
        let m0 = t.rows[0].models[0].unwrap();
        assert!((m0.error - 0.01 / 11.80).abs() < 1e-12);
        assert!(t.rows[3].models[0].is_none());
        assert_eq!(t.unexplained[0].pairs.len(), 1);
        assert_eq!(t.unexplained[0].pairs[0].frequency_hz, 70.0);
        assert_eq!(t.unexplained[0].real, vec![-0.5]);
        let text = table_text(&t, &["LS"]);
        assert!(
            text.contains("mode 4: analytic 102.600 Hz, FD 98.840 Hz (above Nyquist"),
            "{text}"
        );
        assert!(
            text.contains("LS: rigid body 2 pole(s); unexplained pairs: 70.000 Hz ζ 0.300"),
            "{text}"
        );
    }

    #[test]
    fn without_physics_the_first_model_sets_the_rows() {
        let a = pm(&[(10.0, 0.01), (30.0, 0.02)], 1, &[]);
        let b = pm(&[(10.5, 0.01), (50.0, 0.02)], 0, &[]);
        let t = modes_table(None, &[a, b], 0.005);
        assert_eq!(t.rows.len(), 2);
        assert!(t.rows[0].analytic_hz.is_none() && t.rows[0].scheme.is_none());
        assert!((t.rows[0].models[1].unwrap().error - 0.05).abs() < 1e-12);
        assert!(t.rows[1].models[1].is_none());
        assert_eq!(t.unexplained[1].pairs.len(), 1);
    }

    #[test]
    fn the_report_list_puts_the_rigid_body_first() {
        let dt = 0.005;
        let (re, im) = pole_of_mode(
            Mode {
                frequency_hz: 20.0,
                damping: 0.05,
            },
            dt,
        );
        let m = pole_modes(&[(1.0, 0.0), (re, im), (re, -im)], dt, 0.1);
        let e = mode_entries(&m);
        assert_eq!(e.len(), 2);
        assert_eq!(e[0].kind, "rigid body");
        assert!(e[0].damping.is_nan() && e[0].poles == 1);
        assert!((e[1].frequency_hz - 20.0).abs() < 1e-9);
        let text = serde_json::to_string(&e[0]).unwrap();
        assert_eq!(
            text,
            r#"{"frequency_hz":0.0,"damping":null,"kind":"rigid body","poles":1}"#
        );
    }
}
