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

use super::metrics::metrics;
use crate::engine::model::Predictor;
use crate::engine::model::predict::k_step_ahead;

/// One horizon: `k` steps ahead, or the free run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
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
    let n = u.len().min(y.len());
    let test = split.min(n).max(model.lags().start().min(n))..n;
    let rows = horizons
        .iter()
        .map(|&h| {
            let k = match h {
                Horizon::Steps(k) => k,
                Horizon::Free => n.max(1),
            };
            let p = k_step_ahead(model, &u[..n], &y[..n], k);
            (h, metrics(&y[test.clone()], &p[test.clone()]).rrse)
        })
        .collect();
    HorizonRrse(rows)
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
}
