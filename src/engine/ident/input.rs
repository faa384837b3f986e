//! The one validated identification input ([`IdentInput`]: the input and
//! output samples, the estimation rows, the lags) that least squares, the
//! neural networks, the GA and the job runner all start from, and the one
//! error type of identification ([`IdentError`]): every refusal of the
//! data, of a structure or of a setting of LS, MLP, RBF and GA is one of
//! its variants, in one wording.
//!
//! The checks, made once in [`IdentInput::new`]:
//!
//! ```text
//! len(u) = len(y)                       (LengthMismatch)
//! 0 ≤ start < end ≤ len(y)              (BadRange)
//! ny + nu ≥ 1                           (OutOfRange "ny + nu")
//! u, y finite on max(0, start − lags.start()) .. end   (NonFinite)
//! ```
//!
//! — the last range is every sample a regressor or a target of an
//! estimation row touches. How many regressor rows a method needs depends
//! on the method (`ny + nu` for least squares, one more for the GA's
//! criterion, the network's own count): each asks
//! [`IdentInput::require_rows`]. Units are the data's own; indices are
//! samples.

use std::fmt;
use std::ops::Range;

use crate::engine::core::settings::{OutOfRange, SettingError};
use crate::engine::data::DataSet;
use crate::engine::model::Lags;

/// The unit of the regressor width `ny + nu` in its refusals.
pub(crate) const LAGGED: &str = "lagged outputs and inputs";

/// Everything that can be wrong with an identification's data, structure or
/// settings (least squares, MLP, RBF, GA, model files). Messages are
/// lowercase and name the field, its unit and the valid range. `Debug`
/// prints the message: a derived one would put every variant's and field's
/// name into the wasm for the few `expect`s on validated shapes.
#[derive(Clone, PartialEq)]
pub enum IdentError {
    /// Input and output columns of different lengths.
    LengthMismatch {
        /// Samples in `u`.
        input: usize,
        /// Samples in `y`.
        output: usize,
    },
    /// The estimation range is empty or not inside the data.
    BadRange {
        /// Range start (sample index).
        start: usize,
        /// Range end (exclusive).
        end: usize,
        /// Samples available.
        len: usize,
    },
    /// Fewer regressor rows in the estimation range than the method needs.
    TooFewSamples {
        /// Rows available (estimation samples at or after `first`).
        rows: usize,
        /// Rows needed.
        needed: usize,
        /// The first sample at which every regressor exists.
        first: usize,
    },
    /// A column chosen by name is not in the data set.
    NoColumn {
        /// The name given.
        name: String,
        /// The data set's columns, comma-separated.
        columns: String,
    },
    /// Input and output name the same column.
    SameColumn {
        /// The name both give.
        name: String,
    },
    /// The estimation fraction leaves no usable estimation or test rows.
    BadSplit {
        /// The fraction given.
        fraction: f64,
        /// The first test sample it gives.
        split: usize,
        /// Samples in the data.
        len: usize,
        /// The first sample at which every regressor exists.
        first: usize,
    },
    /// A NaN or infinite sample.
    NonFinite {
        /// "input" or "output".
        signal: &'static str,
        /// Sample index.
        index: usize,
    },
    /// A signal is constant over the estimation part (cannot be normalised).
    ConstantSignal {
        /// "input" or "output".
        signal: &'static str,
    },
    /// The regressor matrix is rank deficient (e.g. a column of zeros, an
    /// input that does not excite the system, or an order far too high for
    /// noise-free data).
    Singular {
        /// Name of the offending regressor when one column is identically
        /// zero, else `None`.
        regressor: Option<String>,
        /// `σ_min / σ_max` of the column-scaled regressor matrix.
        reciprocal_condition: f64,
    },
    /// A numeric value outside its allowed range (limits that are not rows
    /// of a settings table: cross-field limits, internal sizes; the key is
    /// the name as the user sees it, e.g. "ny + nu", "population").
    OutOfRange(OutOfRange),
    /// A setting of a table (`ident::settings`, `ga::settings`) outside its
    /// range, in the one wording of [`crate::engine::core::settings::Setting::parse`].
    Setting(SettingError),
    /// Two settings that do not fit together (e.g. activations vs layers).
    Inconsistent {
        /// What is wrong, lowercase.
        what: String,
    },
    /// The GA has no parameter to search.
    NoParameters,
    /// The GA bounds of parameter `index` are not finite with `lo < hi`.
    InvalidBounds {
        /// Parameter index.
        index: usize,
        /// Lower bound given.
        lo: f64,
        /// Upper bound given.
        hi: f64,
    },
    /// An empty range of model orders.
    NoOrders,
}

impl fmt::Display for IdentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::LengthMismatch { input, output } => write!(
                f,
                "input has {input} samples but output has {output}: they must be equally long"
            ),
            Self::BadRange { start, end, len } => write!(
                f,
                "estimation range {start}..{end} (samples) must be non-empty and inside the data's 0..{len}"
            ),
            Self::TooFewSamples {
                rows,
                needed,
                first,
            } => write!(
                f,
                "too few estimation samples: {rows} usable regressor rows (from sample {first} on), at least {needed} are needed"
            ),
            Self::NoColumn { name, columns } => write!(
                f,
                "column '{name}' is not in the data; its columns are {columns}"
            ),
            Self::SameColumn { name } => write!(
                f,
                "input and output both name column '{name}'; they must differ"
            ),
            Self::BadSplit {
                fraction,
                split,
                len,
                first,
            } => write!(
                f,
                "estimation fraction {fraction} leaves no usable estimation or test samples: {len} samples split at {split}, and the model's regressors start at sample {first}"
            ),
            Self::NonFinite { signal, index } => {
                write!(f, "{signal} sample {index} is not a finite number")
            }
            Self::ConstantSignal { signal } => write!(
                f,
                "the {signal} is constant over the estimation part and cannot be normalised"
            ),
            Self::Singular {
                regressor: Some(name),
                ..
            } => write!(
                f,
                "singular regressors: {name} is zero over the estimation range (no excitation); reduce ny/nu or use other data"
            ),
            Self::Singular {
                regressor: None,
                reciprocal_condition,
            } => write!(
                f,
                "singular regressors: the lagged inputs and outputs are linearly dependent (reciprocal condition {reciprocal_condition:.1e}); reduce ny/nu or use a richer input"
            ),
            Self::OutOfRange(e) => e.fmt(f),
            Self::Setting(e) => write!(f, "{e}"),
            Self::Inconsistent { what } => write!(f, "{what}"),
            Self::NoParameters => write!(f, "ga needs at least one parameter to search"),
            Self::InvalidBounds { index, lo, hi } => write!(
                f,
                "ga bounds of parameter {index} are [{lo}, {hi}]; they must be finite with lower < upper"
            ),
            Self::NoOrders => write!(f, "the range of model orders to attempt is empty"),
        }
    }
}

impl fmt::Debug for IdentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl std::error::Error for IdentError {}

impl From<OutOfRange> for IdentError {
    fn from(e: OutOfRange) -> IdentError {
        IdentError::OutOfRange(e)
    }
}

/// A checked identification input: equally long finite columns, a
/// non-empty estimation range inside them, at least one regressor.
#[derive(Clone, Copy, Debug)]
pub struct IdentInput<'a> {
    /// Input samples.
    pub u: &'a [f64],
    /// Output samples, as many as `u`.
    pub y: &'a [f64],
    /// Estimation samples `start..end` (indices of the targets `y(t)`).
    pub estimation: (usize, usize),
    /// The lag structure.
    pub lags: Lags,
}

impl<'a> IdentInput<'a> {
    /// Checks `u`, `y`, `estimation` and `lags` (see the module's list).
    ///
    /// # Errors
    /// [`IdentError::LengthMismatch`], [`IdentError::BadRange`],
    /// [`IdentError::OutOfRange`] for `ny + nu = 0`, [`IdentError::NonFinite`].
    // One copy for its seven callers (wasm size), never inlined into each.
    #[inline(never)]
    pub fn new(
        u: &'a [f64],
        y: &'a [f64],
        estimation: Range<usize>,
        lags: Lags,
    ) -> Result<Self, IdentError> {
        if u.len() != y.len() {
            return Err(IdentError::LengthMismatch {
                input: u.len(),
                output: y.len(),
            });
        }
        let Range { start, end } = estimation;
        if start >= end || end > y.len() {
            return Err(IdentError::BadRange {
                start,
                end,
                len: y.len(),
            });
        }
        if lags.ny + lags.nu == 0 {
            let width = OutOfRange::new("ny + nu", LAGGED, 0.0, 1.0, f64::INFINITY);
            return Err(width.whole().into());
        }
        let input = IdentInput {
            u,
            y,
            estimation: (start, end),
            lags,
        };
        input.check_finite(start.saturating_sub(lags.start())..end)?;
        Ok(input)
    }

    /// The estimation range.
    pub fn range(&self) -> Range<usize> {
        self.estimation.0..self.estimation.1
    }

    /// The first estimation sample whose regressors all exist.
    pub fn first(&self) -> usize {
        self.estimation.0.max(self.lags.start())
    }

    /// Regressor rows in the estimation range (`end − first`).
    pub fn rows(&self) -> usize {
        self.estimation.1.saturating_sub(self.first())
    }

    /// The rows, when there are at least `needed`.
    ///
    /// # Errors
    /// [`IdentError::TooFewSamples`] otherwise.
    pub fn require_rows(&self, needed: usize) -> Result<usize, IdentError> {
        let rows = self.rows();
        if rows < needed {
            return Err(IdentError::TooFewSamples {
                rows,
                needed,
                first: self.first(),
            });
        }
        Ok(rows)
    }

    /// The estimation part alone as the data (`u[start..end]`, rows
    /// `0..end−start`): what a method sees that copies it and lets its lags
    /// start inside it (the GA's objective).
    pub fn estimation_part(&self) -> IdentInput<'a> {
        let r = self.range();
        IdentInput {
            u: &self.u[r.clone()],
            y: &self.y[r.clone()],
            estimation: (0, r.len()),
            lags: self.lags,
        }
    }

    /// `Ok` when input and output are finite on `range` (clipped to the
    /// data), else the first non-finite sample (output before input).
    ///
    /// # Errors
    /// [`IdentError::NonFinite`].
    pub fn check_finite(&self, range: Range<usize>) -> Result<(), IdentError> {
        let range = range.start.min(self.y.len())..range.end.min(self.y.len());
        for (signal, v) in [("output", self.y), ("input", self.u)] {
            if let Some(k) = v[range.clone()].iter().position(|x| !x.is_finite()) {
                return Err(IdentError::NonFinite {
                    signal,
                    index: range.start + k,
                });
            }
        }
        Ok(())
    }
}

/// The first test sample of `n` samples split at `fraction` (estimation
/// `0..split`): `round(fraction · n)`, as the CLI's `--split` and the page's
/// estimation fraction both define it.
pub fn split_index(n: usize, fraction: f64) -> usize {
    (fraction * n as f64).round() as usize
}

/// The input and output columns of a data set chosen by name, split at an
/// estimation fraction: what the CLI's `--input`, `--output`, `--split` and
/// the page's data chooser give, before a method's lags are known.
#[derive(Clone, Copy, Debug)]
pub struct Columns<'a> {
    /// Input samples.
    pub u: &'a [f64],
    /// Output samples.
    pub y: &'a [f64],
    /// The estimation fraction.
    pub fraction: f64,
    /// First test sample: `0..split` estimate ([`split_index`]).
    pub split: usize,
}

impl<'a> Columns<'a> {
    /// Columns `input` and `output` of `data` (distinct, present), split at
    /// `fraction` (a value of its settings row, checked there).
    ///
    /// # Errors
    /// [`IdentError::NoColumn`], [`IdentError::SameColumn`].
    pub fn choose(
        data: &'a DataSet,
        input: &str,
        output: &str,
        fraction: f64,
    ) -> Result<Self, IdentError> {
        let column = |name: &str| {
            data.column(name).ok_or_else(|| IdentError::NoColumn {
                name: name.to_string(),
                columns: data.names.join(", "),
            })
        };
        let (u, y) = (column(input)?, column(output)?);
        if input == output {
            return Err(IdentError::SameColumn {
                name: input.to_string(),
            });
        }
        Ok(Columns {
            u,
            y,
            fraction,
            split: split_index(data.len(), fraction),
        })
    }

    /// The identification input of these columns with `lags`, estimating on
    /// `0..split`; the split must leave a regressor row on each side.
    ///
    /// # Errors
    /// [`IdentError::BadSplit`], or those of [`IdentInput::new`].
    pub fn with_lags(&self, lags: Lags) -> Result<IdentInput<'a>, IdentError> {
        let len = self.y.len();
        if self.split <= lags.start() || self.split >= len {
            return Err(IdentError::BadSplit {
                fraction: self.fraction,
                split: self.split,
                len,
                first: lags.start(),
            });
        }
        IdentInput::new(self.u, self.y, 0..self.split, lags)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAGS: Lags = Lags::new(2, 2, 1);

    #[test]
    fn every_check_names_what_is_wrong() {
        let u = vec![1.0; 20];
        let y = vec![2.0; 20];
        assert!(matches!(
            IdentInput::new(&u, &y[..19], 0..10, LAGS),
            Err(IdentError::LengthMismatch {
                input: 20,
                output: 19
            })
        ));
        for (start, end) in [(0, 0), (5, 3), (0, 21)] {
            assert!(matches!(
                IdentInput::new(&u, &y, start..end, LAGS),
                Err(IdentError::BadRange { len: 20, .. })
            ));
        }
        let none = Lags::new(0, 0, 1);
        assert_eq!(
            IdentInput::new(&u, &y, 0..10, none)
                .unwrap_err()
                .to_string(),
            "ny + nu (lagged outputs and inputs) must be a whole number in 1.., got '0'"
        );
        let mut bad = y.clone();
        bad[9] = f64::NAN;
        assert_eq!(
            IdentInput::new(&u, &bad, 0..10, LAGS).unwrap_err(),
            IdentError::NonFinite {
                signal: "output",
                index: 9
            }
        );
        // A sample after the estimation part is not the fit's business...
        assert!(IdentInput::new(&u, &bad, 0..9, LAGS).is_ok());
        // ... but one in the lag history of the first estimation row is.
        assert!(IdentInput::new(&u, &bad, 11..20, LAGS).is_err());
        assert!(IdentInput::new(&u, &bad, 12..20, LAGS).is_ok());
    }

    #[test]
    fn rows_count_from_the_first_full_regressor() {
        let u = vec![1.0; 20];
        let y = vec![2.0; 20];
        let i = IdentInput::new(&u, &y, 0..10, LAGS).unwrap();
        // lags.start() = max(ny, delay + nu − 1) = 2.
        assert_eq!((i.first(), i.rows()), (2, 8));
        assert_eq!(i.require_rows(8), Ok(8));
        assert_eq!(
            i.require_rows(9).unwrap_err().to_string(),
            "too few estimation samples: 8 usable regressor rows (from sample 2 on), at least 9 are needed"
        );
        let late = IdentInput::new(&u, &y, 5..10, LAGS).unwrap();
        assert_eq!((late.first(), late.rows()), (5, 5));
        let part = late.estimation_part();
        assert_eq!((part.u.len(), part.first(), part.rows()), (5, 2, 3));
        assert_eq!(split_index(2933, 0.5), 1467);
    }

    #[test]
    fn columns_by_name_and_the_split_against_the_lags() {
        let data = DataSet {
            names: vec!["t".into(), "torque".into(), "hub_angle".into()],
            columns: vec![
                (0..10).map(f64::from).collect(),
                vec![1.0; 10],
                vec![2.0; 10],
            ],
            sample_period: 0.01,
            source: String::new(),
            name: String::new(),
            prepared: String::new(),
        };
        let c = Columns::choose(&data, "torque", "hub_angle", 0.5).unwrap();
        assert_eq!((c.u[0], c.y[0], c.split), (1.0, 2.0, 5));
        for (input, output, want) in [
            (
                "force",
                "hub_angle",
                "column 'force' is not in the data; its columns are t, torque, hub_angle",
            ),
            (
                "torque",
                "torque",
                "input and output both name column 'torque'; they must differ",
            ),
        ] {
            let e = Columns::choose(&data, input, output, 0.5).unwrap_err();
            assert_eq!(e.to_string(), want);
        }
        assert!(c.with_lags(LAGS).is_ok());
        let late = Lags { ny: 5, ..LAGS };
        assert_eq!(
            c.with_lags(late).unwrap_err().to_string(),
            "estimation fraction 0.5 leaves no usable estimation or test samples: 10 samples split at 5, and the model's regressors start at sample 5"
        );
        let all = Columns::choose(&data, "torque", "hub_angle", 1.0).unwrap();
        assert!(matches!(
            all.with_lags(LAGS),
            Err(IdentError::BadSplit { split: 10, .. })
        ));
    }
}
