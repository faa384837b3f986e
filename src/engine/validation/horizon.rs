//! Error against horizon: a model's test-part RRSE when it predicts `k`
//! steps ahead (`model::predict::k_step_ahead`), for a list of horizons
//! ending with the free run. Students compare a one-step fit of one model
//! with a free-run fit of another; the curve shows how far apart the two
//! figures of one model already are.
//!
//! `k = 1` is the one-step-ahead prediction and `k ≥ N` the free run from
//! sample 0, so the curve's ends are the report's `test.osa.rrse` and
//! `test.mpo.rrse` exactly (the same predictions, the same metric). Cost:
//! `O(N·k)` model evaluations per horizon.

use serde::de::{Deserializer, MapAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Range;

use super::metrics::rrse_of_sse;
use crate::engine::model::Predictor;
use crate::engine::model::predict::{k_step_ahead, k_step_ahead_range};

/// One horizon: `k` steps ahead, or the free run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Horizon {
    /// `k ≥ 1` steps ahead.
    Steps(usize),
    /// The model predicted output, fed back from its own outputs throughout.
    Free,
}

/// The report's horizons: 1, 2, 5, 10, 20, 50 steps and the free run.
pub const DEFAULT_HORIZONS: [Horizon; 7] = [
    Horizon::Steps(1),
    Horizon::Steps(2),
    Horizon::Steps(5),
    Horizon::Steps(10),
    Horizon::Steps(20),
    Horizon::Steps(50),
    Horizon::Free,
];

impl Horizon {
    /// The report's key: `"1"`, `"2"`, … or `"inf"`.
    pub fn key(self) -> String {
        match self {
            Horizon::Steps(k) => k.to_string(),
            Horizon::Free => "inf".to_string(),
        }
    }

    /// How a fit figure names it: "1 step", "5 steps", "free run".
    pub fn label(self) -> String {
        match self {
            Horizon::Steps(1) => "1 step".to_string(),
            Horizon::Steps(k) => format!("{k} steps"),
            Horizon::Free => "free run".to_string(),
        }
    }

    /// Reads a key (`"inf"`, `"free"` or a whole number of steps in
    /// 1..=100000); `None` otherwise.
    pub fn parse(text: &str) -> Option<Horizon> {
        match text.trim() {
            "inf" | "free" => Some(Horizon::Free),
            t => t
                .parse::<usize>()
                .ok()
                .filter(|k| (1..=100_000).contains(k))
                .map(Horizon::Steps),
        }
    }
}

/// Reads `--horizons 1,5,inf`: ascending, without repeats; the error names
/// the option's range.
pub fn parse_horizons(text: &str) -> Result<Vec<Horizon>, String> {
    let mut out = Vec::new();
    for part in text.split(',') {
        match Horizon::parse(part) {
            Some(h) => out.push(h),
            None => {
                return Err(format!(
                    "horizons must be whole numbers of steps in 1..=100000 or 'inf', separated by commas, got '{}'",
                    part.trim()
                ));
            }
        }
    }
    out.sort();
    out.dedup();
    Ok(out)
}

/// Test RRSE per horizon, in the order given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HorizonRrse(pub Vec<(Horizon, f64)>);

impl HorizonRrse {
    /// The RRSE at `h`, if computed.
    pub fn get(&self, h: Horizon) -> Option<f64> {
        self.0.iter().find(|(k, _)| *k == h).map(|(_, v)| *v)
    }
}

/// The RRSE of `model` on the test part `max(split, start)..N` of `(u, y)`
/// at every horizon of `horizons` (the free run from sample 0, as
/// `validation::evaluate`'s).
pub fn horizon_rrse(
    model: &dyn Predictor,
    u: &[f64],
    y: &[f64],
    split: usize,
    horizons: &[Horizon],
) -> HorizonRrse {
    HorizonRrse(
        horizons
            .iter()
            .map(|&h| (h, rrse_at(model, u, y, split, h)))
            .collect(),
    )
}

/// One entry of [`horizon_rrse`]: the test RRSE at horizon `h`. Only the
/// test part is predicted.
pub fn rrse_at(model: &dyn Predictor, u: &[f64], y: &[f64], split: usize, h: Horizon) -> f64 {
    let test = test_part(model, u.len().min(y.len()), split);
    rrse_of_sse(&y[test.clone()], sse_part(model, u, y, h, test))
}

/// The test part of a record of `n` samples split at `split`:
/// `max(split, lags.start())..n`, as `validation::evaluate`'s.
pub fn test_part(model: &dyn Predictor, n: usize, split: usize) -> Range<usize> {
    split.min(n).max(model.lags().start().min(n))..n
}

/// `Σ (y - ŷ)²` of the predictions at horizon `h` at the instants of
/// `range` (the free run from sample 0, whatever the range). Summed over
/// consecutive ranges covering the test part and passed to
/// [`rrse_of_sse`], it is [`rrse_at`] (the page computes a horizon a part
/// at a time, [`parts`]).
pub fn sse_part(
    model: &dyn Predictor,
    u: &[f64],
    y: &[f64],
    h: Horizon,
    range: Range<usize>,
) -> f64 {
    let n = u.len().min(y.len());
    let range = range.start.min(n)..range.end.min(n);
    let p = match h {
        Horizon::Steps(k) if k < n => k_step_ahead_range(model, &u[..n], &y[..n], k, range.clone()),
        _ => k_step_ahead(model, &u[..n], &y[..n], n.max(1))[range.clone()].to_vec(),
    };
    y[range]
        .iter()
        .zip(&p)
        .map(|(a, b)| (a - b) * (a - b))
        .sum()
}

/// `range` cut into consecutive parts of at most about `budget` model
/// evaluations each at `k` steps ahead (`k` per instant); one part for the
/// free run, which is sequential from sample 0.
pub fn parts(range: Range<usize>, h: Horizon, budget: usize) -> Vec<Range<usize>> {
    let per = match h {
        Horizon::Steps(k) => (budget / k.max(1)).max(1),
        Horizon::Free => range.len().max(1),
    };
    let mut out = Vec::new();
    let mut from = range.start;
    while from < range.end {
        let to = (from + per).min(range.end);
        out.push(from..to);
        from = to;
    }
    out
}

impl Serialize for HorizonRrse {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (h, v) in &self.0 {
            // Non-finite as null, as every other figure of the report.
            m.serialize_entry(&h.key(), &v.is_finite().then_some(*v))?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for HorizonRrse {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = HorizonRrse;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an object of RRSE by horizon (\"1\" … \"inf\")")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<HorizonRrse, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = a.next_entry::<String, Option<f64>>()? {
                    let h = Horizon::parse(&k)
                        .ok_or_else(|| serde::de::Error::custom(format!("horizon '{k}'")))?;
                    out.push((h, v.unwrap_or(f64::NAN)));
                }
                out.sort_by_key(|(h, _)| *h);
                Ok(HorizonRrse(out))
            }
        }
        d.deserialize_map(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_labels_and_the_option() {
        assert_eq!(Horizon::Free.key(), "inf");
        assert_eq!(Horizon::Steps(1).label(), "1 step");
        assert_eq!(Horizon::Steps(5).label(), "5 steps");
        assert_eq!(
            parse_horizons("inf, 5,1,5").unwrap(),
            vec![Horizon::Steps(1), Horizon::Steps(5), Horizon::Free]
        );
        assert_eq!(
            parse_horizons("1,0").unwrap_err(),
            "horizons must be whole numbers of steps in 1..=100000 or 'inf', separated by commas, got '0'"
        );
        let h = HorizonRrse(vec![(Horizon::Steps(2), 0.5), (Horizon::Free, f64::NAN)]);
        let text = serde_json::to_string(&h).unwrap();
        assert_eq!(text, r#"{"2":0.5,"inf":null}"#);
        let back: HorizonRrse = serde_json::from_str(&text).unwrap();
        assert_eq!(back.0[0], (Horizon::Steps(2), 0.5));
        assert!(back.get(Horizon::Free).unwrap().is_nan());
    }

    #[test]
    fn parts_summed_give_the_horizon_rrse_of_the_whole_prediction() {
        use crate::engine::ident::arx::ArxModel;
        use crate::engine::model::Lags;
        use crate::engine::validation::metrics::metrics;
        let m = ArxModel {
            lags: Lags::new(2, 2, 1),
            a: vec![1.5, -0.7],
            b: vec![0.3, 0.1],
        };
        let n = 400;
        let u: Vec<f64> = (0..n).map(|k| ((k * 7 % 11) as f64 - 5.0) / 3.0).collect();
        // A system near the model, so every horizon's error differs.
        let mut y = vec![0.0; n];
        for t in 2..n {
            y[t] = 1.45 * y[t - 1] - 0.68 * y[t - 2]
                + 0.3 * u[t - 1]
                + 0.12 * u[t - 2]
                + 0.01 * ((t * 13 % 17) as f64 - 8.0);
        }
        let split = 150;
        let test = test_part(&m, n, split);
        assert_eq!(test, 150..400);
        for h in DEFAULT_HORIZONS {
            // The definition: the metric of the whole k-step prediction.
            let k = match h {
                Horizon::Steps(k) => k,
                Horizon::Free => n,
            };
            let p = k_step_ahead(&m, &u, &y, k);
            let want = metrics(&y[test.clone()], &p[test.clone()]).rrse;
            assert!(
                (rrse_at(&m, &u, &y, split, h) - want).abs() <= 1e-12 * want,
                "{h:?}"
            );
            let ps = parts(test.clone(), h, 600);
            // Consecutive, covering the test part, each within the budget.
            assert_eq!(ps.first().unwrap().start, 150);
            assert_eq!(ps.last().unwrap().end, 400);
            assert!(ps.windows(2).all(|w| w[0].end == w[1].start));
            if let Horizon::Steps(k) = h {
                assert!(ps.iter().all(|r| r.len() * k <= 600.max(k)), "{h:?}");
            }
            let sse: f64 = ps.into_iter().map(|r| sse_part(&m, &u, &y, h, r)).sum();
            let r = rrse_of_sse(&y[test.clone()], sse);
            assert!(
                (r - want).abs() <= 1e-12 * want,
                "{h:?}: {r} against {want}"
            );
        }
    }
}
