//! Data preparation before any model (docs/interfaces.md §2.4): a
//! [`Recipe`] of steps in the page's own words, applied in order to every
//! column of a [`DataSet`], as MATLAB's Preprocess step and
//! ControlSystemIdentification.jl's `detrend`/`prefilter` do.
//!
//! ```text
//! remove mean; detrend; bandpass 1 60; decimate 2; delay 1
//! ```
//!
//! | step | what it does |
//! |---|---|
//! | `remove mean` | every column minus its mean |
//! | `detrend` (`remove trend`, `remove linear trend`) | every column minus its least-squares line `a + b·k` |
//! | `bandpass F1 F2` | zero-phase Butterworth band-pass F1..F2 Hz (`signal::filter`: order-4 edges, forward–backward) |
//! | `lowpass F`, `highpass F` | one zero-phase edge |
//! | `decimate Q` | the zero-phase anti-alias low-pass (order 8 at 0.8 of the new Nyquist frequency), then every Q-th row from the first; the sample period × Q |
//! | `delay N` | every column but the input N rows earlier: row k pairs u(k) with y(k+N) (an N-sample dead time taken out); the last N rows go |
//!
//! Steps are separated by `;` or line ends, case and extra spaces do not
//! matter, a frequency may carry `Hz` after it. Input and output are
//! filtered alike, so the relation between them is kept (a linear filter
//! commutes with a linear system; at the ends the filters' transients
//! remain). A refusal names the step by its number and text, then the
//! field, unit and range ([`RecipeError`]); nothing here panics on any text
//! or data.
//!
//! The prepared data set says what was done: its `prepared` field holds
//! the recipe (written in the CSV's `# prepared:` line), its name gains a
//! word per step ("DaISy arm · detrended · ÷2"), and a model identified on
//! it records the recipe, which validation applies to new data.

use std::fmt;

use super::{DataSet, MIN_ROWS};
use crate::engine::core::settings::{Setting, row};
use crate::engine::signal::filter::{EDGE_ORDER, Filter};
use crate::engine::signal::stats::detrend;

/// `decimate Q`: the factor.
pub const DECIMATE: Setting = row(
    "decimate",
    "Decimation factor",
    "",
    2.0,
    100.0,
    true,
    2.0,
    "keep every Q-th row after the anti-alias filter",
);

/// `delay N`: the output's shift in rows.
pub const DELAY: Setting = row(
    "delay",
    "Output delay",
    "samples",
    1.0,
    10000.0,
    true,
    1.0,
    "rows the outputs move earlier against the input",
);

/// A filter edge's frequency (its upper limit is the data's Nyquist
/// frequency at that step, checked when the recipe is applied).
pub const EDGE: Setting = row(
    "frequency",
    "Filter edge",
    "Hz",
    1e-6,
    1e9,
    false,
    1.0,
    "a band edge, below the Nyquist frequency of the data",
);

/// One preparation step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// Every column minus its mean.
    RemoveMean,
    /// Every column minus its least-squares line.
    Detrend,
    /// Zero-phase band-pass `low..high` Hz.
    Bandpass { low: f64, high: f64 },
    /// Zero-phase low-pass at this many Hz.
    Lowpass(f64),
    /// Zero-phase high-pass at this many Hz.
    Highpass(f64),
    /// Anti-alias filter, then every Q-th row.
    Decimate(usize),
    /// The outputs N rows earlier against the input.
    Delay(usize),
}

impl fmt::Display for Step {
    /// The step in the recipe's canonical words (it parses back to itself).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Step::RemoveMean => f.write_str("remove mean"),
            Step::Detrend => f.write_str("detrend"),
            Step::Bandpass { low, high } => write!(f, "bandpass {low} {high}"),
            Step::Lowpass(c) => write!(f, "lowpass {c}"),
            Step::Highpass(c) => write!(f, "highpass {c}"),
            Step::Decimate(q) => write!(f, "decimate {q}"),
            Step::Delay(n) => write!(f, "delay {n}"),
        }
    }
}

impl Step {
    /// What the step adds to a data set's name ("detrended", "÷2").
    pub fn tag(&self) -> String {
        match self {
            Step::RemoveMean => "mean removed".into(),
            Step::Detrend => "detrended".into(),
            Step::Bandpass { low, high } => format!("band-pass {low}–{high} Hz"),
            Step::Lowpass(c) => format!("low-pass {c} Hz"),
            Step::Highpass(c) => format!("high-pass {c} Hz"),
            Step::Decimate(q) => format!("÷{q}"),
            Step::Delay(n) => format!("delayed {n}"),
        }
    }
}

/// Why a recipe or one of its steps was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RecipeError {
    /// 1-based number of the step; 0 for the whole recipe.
    pub step: usize,
    /// The step's text as given.
    pub text: String,
    /// Lowercase reason naming the field, its unit and range.
    pub reason: String,
}

impl fmt::Display for RecipeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.step == 0 {
            f.write_str(&self.reason)
        } else {
            write!(f, "step {} '{}': {}", self.step, self.text, self.reason)
        }
    }
}

impl std::error::Error for RecipeError {}

/// Steps applied in order (module docs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recipe {
    /// The steps, first applied first.
    pub steps: Vec<Step>,
}

impl fmt::Display for Recipe {
    /// The canonical text: the steps joined by `; ` (empty for none).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.steps.iter().enumerate() {
            if i > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{s}")?;
        }
        Ok(())
    }
}

/// Longest recipe text read (a pasted file is no recipe).
const MAX_TEXT: usize = 4096;
/// Most steps in one recipe.
const MAX_STEPS: usize = 64;

const KNOWN: &str =
    "use remove mean, detrend, bandpass F1 F2, lowpass F, highpass F, decimate Q or delay N";

/// Parses one step's words (lowercase) or says why not.
fn step_of(words: &[&str]) -> Result<Step, String> {
    let number = |s: &Setting, t: &str| s.parse(t).map_err(|e| e.message);
    // A frequency may be followed by its unit.
    let freqs: Vec<&str> = words
        .iter()
        .skip(1)
        .copied()
        .filter(|w| *w != "hz")
        .collect();
    let freq = |t: &str, which: &str| {
        let t = t.strip_suffix("hz").unwrap_or(t);
        EDGE.parse(t).map_err(|_| {
            format!(
                "{which} (Hz) must be a number in {}..=1e9, got '{t}'",
                crate::engine::core::settings::num(EDGE.min)
            )
        })
    };
    match (words[0], words.len()) {
        ("mean", 1) => Ok(Step::RemoveMean),
        ("remove", 2) if words[1] == "mean" => Ok(Step::RemoveMean),
        ("detrend", 1) => Ok(Step::Detrend),
        ("remove", 2) if words[1] == "trend" => Ok(Step::Detrend),
        ("remove", 3) if words[1] == "linear" && words[2] == "trend" => Ok(Step::Detrend),
        ("bandpass" | "band-pass", _) => match freqs.as_slice() {
            [lo, hi] => {
                let (low, high) = (freq(lo, "low edge")?, freq(hi, "high edge")?);
                if low < high {
                    Ok(Step::Bandpass { low, high })
                } else {
                    Err(format!(
                        "the low edge ({low} Hz) must be below the high edge ({high} Hz)"
                    ))
                }
            }
            _ => {
                Err("a band-pass takes two frequencies in Hz, low and high: 'bandpass 1 60'".into())
            }
        },
        ("lowpass" | "low-pass", _) => match freqs.as_slice() {
            [f] => freq(f, "cutoff").map(Step::Lowpass),
            _ => Err("a low-pass takes one cutoff in Hz: 'lowpass 60'".into()),
        },
        ("highpass" | "high-pass", _) => match freqs.as_slice() {
            [f] => freq(f, "cutoff").map(Step::Highpass),
            _ => Err("a high-pass takes one cutoff in Hz: 'highpass 1'".into()),
        },
        ("decimate", 2) => number(&DECIMATE, words[1]).map(|q| Step::Decimate(q as usize)),
        ("decimate", _) => Err("decimate takes one whole factor: 'decimate 2'".into()),
        ("delay", 2) => number(&DELAY, words[1]).map(|n| Step::Delay(n as usize)),
        ("delay", _) => Err("delay takes one whole number of samples: 'delay 1'".into()),
        _ => Err(format!("unknown step: {KNOWN}")),
    }
}

impl Recipe {
    /// Parses a recipe: steps separated by `;` or line ends (module docs).
    /// Blank text is the empty recipe.
    pub fn parse(text: &str) -> Result<Recipe, RecipeError> {
        let whole = |reason: String| RecipeError {
            step: 0,
            text: String::new(),
            reason,
        };
        if text.len() > MAX_TEXT {
            return Err(whole(format!(
                "the recipe is {} characters, more than {MAX_TEXT}",
                text.len()
            )));
        }
        let mut steps = Vec::new();
        let parts = text.split([';', '\n', '\r']).map(str::trim);
        for (i, part) in parts.filter(|p| !p.is_empty()).enumerate() {
            if i == MAX_STEPS {
                return Err(whole(format!("more than {MAX_STEPS} steps")));
            }
            // The recipe's words are ASCII; Unicode case mapping would ship
            // its tables in the page's wasm for nothing.
            let lower = part.to_ascii_lowercase();
            let words: Vec<&str> = lower.split_whitespace().collect();
            let step = step_of(&words).map_err(|reason| RecipeError {
                step: i + 1,
                text: part.to_string(),
                reason,
            })?;
            steps.push(step);
        }
        Ok(Recipe { steps })
    }

    /// No step.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// This recipe, then `next`.
    pub fn then(&self, next: &Recipe) -> Recipe {
        let mut steps = self.steps.clone();
        steps.extend_from_slice(&next.steps);
        Recipe { steps }
    }

    /// What remains of `self` after `done` was applied: `Some` when `done`
    /// is its first steps (or none), else `None` (data prepared otherwise).
    pub fn after(&self, done: &Recipe) -> Option<Recipe> {
        self.steps.starts_with(&done.steps).then(|| Recipe {
            steps: self.steps[done.steps.len()..].to_vec(),
        })
    }

    /// Applies the steps in order to every column of `data` (`input` names
    /// the input column, which a `delay` step leaves in place). The result's
    /// `prepared`, `name` and `source` say what was done.
    pub fn apply(&self, data: &DataSet, input: &str) -> Result<DataSet, RecipeError> {
        let mut out = data.clone();
        for (i, step) in self.steps.iter().enumerate() {
            let fail = |reason: String| RecipeError {
                step: i + 1,
                text: step.to_string(),
                reason,
            };
            apply_step(&mut out, *step, input).map_err(fail)?;
        }
        if self.is_empty() {
            return Ok(out);
        }
        let done = Recipe::parse(&data.prepared)
            .unwrap_or_default()
            .then(self)
            .to_string();
        let mut name = data.display_name().to_string();
        for step in &self.steps {
            name.push_str(" · ");
            name.push_str(&step.tag());
        }
        out.name = name;
        out.source = format!("{}; prepared: {self}", data.source);
        out.prepared = done;
        Ok(out)
    }
}

/// Refuses a frequency at or above the data's Nyquist frequency.
fn below_nyquist(which: &str, f: f64, fs: f64) -> Result<(), String> {
    if f < fs / 2.0 {
        Ok(())
    } else {
        Err(format!(
            "the {which} (Hz) must be below the Nyquist frequency of the data at this step, {} Hz, got {f}",
            hz(fs / 2.0)
        ))
    }
}

/// A frequency to four decimals, without trailing zeros ("97.7364", "25").
fn hz(v: f64) -> String {
    let s = format!("{v:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The rows a step leaves must still make a data set.
fn enough_rows(rows: usize) -> Result<(), String> {
    if rows >= MIN_ROWS {
        Ok(())
    } else {
        Err(format!(
            "leaves {rows} rows; at least {MIN_ROWS} are needed"
        ))
    }
}

fn apply_step(data: &mut DataSet, step: Step, input: &str) -> Result<(), String> {
    let fs = 1.0 / data.sample_period;
    let n = data.len();
    let filter = match step {
        Step::RemoveMean => {
            for c in &mut data.columns {
                let mean = c.iter().sum::<f64>() / c.len().max(1) as f64;
                c.iter_mut().for_each(|v| *v -= mean);
            }
            return Ok(());
        }
        Step::Detrend => {
            data.columns.iter_mut().for_each(|c| detrend(c));
            return Ok(());
        }
        Step::Bandpass { low, high } => {
            below_nyquist("high edge", high, fs)?;
            Filter::bandpass(fs, low, high)
        }
        Step::Lowpass(c) => {
            below_nyquist("cutoff", c, fs)?;
            Filter::lowpass(fs, c, EDGE_ORDER)
        }
        Step::Highpass(c) => {
            below_nyquist("cutoff", c, fs)?;
            Filter::highpass(fs, c, EDGE_ORDER)
        }
        Step::Decimate(q) => {
            enough_rows(n.div_ceil(q))?;
            let aa = Filter::anti_alias(fs, q);
            for c in &mut data.columns {
                *c = aa.filtfilt(c).into_iter().step_by(q).collect();
            }
            data.sample_period *= q as f64;
            return Ok(());
        }
        Step::Delay(d) => {
            let Some(iu) = data.names.iter().position(|x| x == input) else {
                return Err(format!(
                    "the input column '{input}' is not in the data (columns: {})",
                    data.names.join(", ")
                ));
            };
            enough_rows(n.saturating_sub(d))?;
            for (j, c) in data.columns.iter_mut().enumerate() {
                if j == iu {
                    c.truncate(n - d);
                } else {
                    c.drain(..d);
                }
            }
            return Ok(());
        }
    };
    for c in &mut data.columns {
        *c = filter.filtfilt(c);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_page_words_and_prints_them_back() {
        let r = Recipe::parse("Remove mean; DETREND;\n bandpass 1 60 Hz; decimate 2 ;delay 1;")
            .unwrap();
        assert_eq!(
            r.steps,
            vec![
                Step::RemoveMean,
                Step::Detrend,
                Step::Bandpass {
                    low: 1.0,
                    high: 60.0
                },
                Step::Decimate(2),
                Step::Delay(1)
            ]
        );
        assert_eq!(
            r.to_string(),
            "remove mean; detrend; bandpass 1 60; decimate 2; delay 1"
        );
        assert_eq!(Recipe::parse(&r.to_string()).unwrap(), r);
        assert!(Recipe::parse("  ; \n").unwrap().is_empty());
        assert_eq!(
            Recipe::parse("remove linear trend; lowpass 20hz; highpass 0.5")
                .unwrap()
                .to_string(),
            "detrend; lowpass 20; highpass 0.5"
        );
    }

    #[test]
    fn refusals_name_the_step_and_the_range() {
        let e = |t: &str| Recipe::parse(t).unwrap_err().to_string();
        assert_eq!(
            e("detrend; decimate 0"),
            "step 2 'decimate 0': decimation factor must be a whole number in 2..=100, got '0'"
        );
        assert_eq!(
            e("delay 1.5"),
            "step 1 'delay 1.5': output delay (samples) must be a whole number in 1..=10000, got '1.5'"
        );
        assert_eq!(
            e("bandpass 60 1"),
            "step 1 'bandpass 60 1': the low edge (60 Hz) must be below the high edge (1 Hz)"
        );
        assert_eq!(
            e("bandpass x 1"),
            "step 1 'bandpass x 1': low edge (Hz) must be a number in 1e-6..=1e9, got 'x'"
        );
        assert!(e("bandpass 1").contains("two frequencies"));
        assert!(e("smooth").starts_with("step 1 'smooth': unknown step: use remove mean"));
        assert!(e(&"detrend;".repeat(65)).contains("more than 64 steps"));
    }

    fn data(cols: Vec<Vec<f64>>, dt: f64) -> DataSet {
        DataSet {
            names: (0..cols.len())
                .map(|i| ["u", "y", "z"][i].to_string())
                .collect(),
            columns: cols,
            sample_period: dt,
            source: "test".into(),
            name: "arm".into(),
            prepared: String::new(),
        }
    }

    #[test]
    fn apply_names_the_steps_and_records_the_recipe() {
        let n = 400;
        let u: Vec<f64> = (0..n).map(|k| (k as f64 * 0.3).sin() + 2.0).collect();
        let y: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let d = data(vec![u.clone(), y.clone()], 0.01);
        let r = Recipe::parse("remove mean; detrend").unwrap();
        let p = r.apply(&d, "u").unwrap();
        assert_eq!(p.name, "arm · mean removed · detrended");
        assert_eq!(p.prepared, "remove mean; detrend");
        assert!(p.column("y").unwrap().iter().all(|v| v.abs() < 1e-12));
        // A second recipe on top is recorded after the first.
        let q = Recipe::parse("decimate 2").unwrap().apply(&p, "u").unwrap();
        assert_eq!(q.prepared, "remove mean; detrend; decimate 2");
        assert_eq!(q.name, "arm · mean removed · detrended · ÷2");
        assert_eq!((q.len(), q.sample_period), (200, 0.02));
        let full = Recipe::parse(&q.prepared).unwrap();
        assert_eq!(
            full.after(&Recipe::parse(&p.prepared).unwrap())
                .unwrap()
                .to_string(),
            "decimate 2"
        );
        assert_eq!(r.after(&full), None);
    }

    #[test]
    fn delay_pairs_the_input_with_the_later_output() {
        let u: Vec<f64> = (0..20).map(f64::from).collect();
        let y: Vec<f64> = (0..20).map(|k| f64::from(k) * 10.0).collect();
        let p = Recipe::parse("delay 3")
            .unwrap()
            .apply(&data(vec![u, y], 1.0), "u")
            .unwrap();
        assert_eq!(p.len(), 17);
        assert_eq!(p.columns[0][0..2], [0.0, 1.0]);
        assert_eq!(p.columns[1][0..2], [30.0, 40.0]);
        let e = Recipe::parse("delay 3")
            .unwrap()
            .apply(&data(vec![vec![0.0; 20], vec![0.0; 20]], 1.0), "torque");
        assert_eq!(
            e.unwrap_err().to_string(),
            "step 1 'delay 3': the input column 'torque' is not in the data (columns: u, y)"
        );
        let short = Recipe::parse("delay 15")
            .unwrap()
            .apply(&data(vec![vec![0.0; 20], vec![0.0; 20]], 1.0), "u");
        assert_eq!(
            short.unwrap_err().reason,
            "leaves 5 rows; at least 10 are needed"
        );
    }

    #[test]
    fn filters_are_refused_at_or_above_nyquist() {
        let d = data(vec![vec![0.0; 100], vec![1.0; 100]], 0.01);
        let e = Recipe::parse("decimate 2; bandpass 1 30")
            .unwrap()
            .apply(&d, "u")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "step 2 'bandpass 1 30': the high edge (Hz) must be below the Nyquist frequency of the data at this step, 25 Hz, got 30"
        );
        assert!(Recipe::parse("lowpass 50").unwrap().apply(&d, "u").is_err());
        assert!(Recipe::parse("lowpass 49").unwrap().apply(&d, "u").is_ok());
    }

    #[test]
    fn decimate_keeps_a_low_tone_and_removes_an_aliasing_one() {
        // 1000 Hz sampled, ÷4: new Nyquist 125 Hz. A 20 Hz tone is kept at
        // its analytic samples; a 300 Hz one (which would alias to 50 Hz)
        // is removed.
        let (fs, q, n) = (1000.0, 4usize, 8000);
        let tone = |f: f64, k: usize| (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin();
        let low: Vec<f64> = (0..n).map(|k| tone(20.0, k)).collect();
        let alias: Vec<f64> = (0..n).map(|k| tone(300.0, k)).collect();
        let mixed: Vec<f64> = low.iter().zip(&alias).map(|(a, b)| a + b).collect();
        let d = data(vec![low, mixed], 1.0 / fs);
        let p = Recipe::parse("decimate 4").unwrap().apply(&d, "u").unwrap();
        assert_eq!((p.len(), p.sample_period), (n / q, 4.0 / fs));
        // Away from the ends (the filters' transients), sample by sample.
        for r in 100..p.len() - 100 {
            let want = tone(20.0, r * q);
            assert!((p.columns[0][r] - want).abs() < 1e-6, "row {r}");
            assert!((p.columns[1][r] - want).abs() < 1e-6, "row {r}: alias left");
        }
    }
}
