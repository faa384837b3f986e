//! Spectra and frequency responses kept per record: a redraw that asks for
//! the spectrum of the same samples again (a signal switched back, a section
//! reopened, a model selected again) gets it without a Welch estimate. Keyed
//! by the samples themselves (their count, sample period and an FNV-1a hash
//! of their bits), so a key cannot outlive what it describes and two equal
//! records share one entry; a few recent entries are kept.

use std::cell::RefCell;
use std::rc::Rc;

/// Entries kept per kind: the signals of a run and their spectra in two
/// scales, a reference run's, a few models' predictions.
const KEPT: usize = 32;

/// FNV-1a over the bits of every sample, with the count and the period.
pub fn record_key(samples: &[&[f64]], dt: f64) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |v: u64| {
        h ^= v;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    };
    eat(dt.to_bits());
    for s in samples {
        eat(s.len() as u64);
        for v in *s {
            eat(v.to_bits());
        }
    }
    h
}

/// FNV-1a over a text's bytes, from `seed` (another key: a model file's
/// text over the record it is validated on).
pub fn text_key(text: &str, seed: u64) -> u64 {
    text.bytes().fold(seed ^ 0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Most recent first.
pub struct Cache<T> {
    entries: RefCell<Vec<(u64, Rc<T>)>>,
}

impl<T> Cache<T> {
    pub const fn new() -> Self {
        Cache {
            entries: RefCell::new(Vec::new()),
        }
    }

    /// The value of `key`, computed by `make` if it is not kept.
    pub fn get_or(&self, key: u64, make: impl FnOnce() -> T) -> Rc<T> {
        let found = {
            let mut e = self.entries.borrow_mut();
            e.iter().position(|(k, _)| *k == key).map(|i| {
                let hit = e.remove(i);
                let v = hit.1.clone();
                e.insert(0, hit);
                v
            })
        };
        if let Some(v) = found {
            return v;
        }
        // Computed with the cache unborrowed: `make` may use another cache.
        let v = Rc::new(make());
        let mut e = self.entries.borrow_mut();
        e.insert(0, (key, v.clone()));
        e.truncate(KEPT);
        v
    }
}
