//! Figures of the Validation section computed a model at a time: what a
//! table or chart of every model needs from each (its modes, its frequency
//! response, its error at a horizon) is computed in a piece of the page's
//! queue of its own (`ui::scheduler`) and kept while the section is open,
//! so a section of many models fills in without one long task, and a
//! redraw, another model joining or the selection changing computes only
//! what is new (a model's evaluation, kept per record by `validated`, is
//! not recomputed even when the section opens again).
//!
//! Used from a deferred effect (`scheduler::deferred`): [`PerModel::gather`]
//! returns the figures kept for the keys asked for and queues the first
//! missing one; its piece stores it and wakes the effect, which queues the
//! next, until all are in. Figures are kept type-erased under a hash of
//! their key ([`key_of`]), so every kind of figure shares one store's code
//! in the wasm.

use std::any::Any;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::rc::Rc;

use leptos::prelude::*;

use crate::engine::data::DataSet;
use crate::ui::scheduler;
use crate::ui::state::TrainedModel;

/// A figure kept: `None` when computed and there is none (a network has no
/// modes).
type Kept = Option<Rc<dyn Any>>;

/// The key of a figure: a hash of what it is computed from (a model and
/// its record, a horizon, a part).
pub fn key_of(what: impl Hash) -> u64 {
    let mut h = DefaultHasher::new();
    what.hash(&mut h);
    h.finish()
}

/// The key of `m` on the record `data` (its source and length).
pub fn model_key(m: &TrainedModel, data: &DataSet) -> u64 {
    key_of((m.id, &data.source, data.len()))
}

/// Figures per key, computed one per piece of the page's queue.
#[derive(Clone, Copy)]
pub struct PerModel {
    kept: StoredValue<Vec<(u64, Kept)>, LocalStorage>,
    /// Bumped when a figure is stored: the effect that gathers re-runs.
    computed: RwSignal<u32>,
    piece: u64,
    what: &'static str,
}

/// What [`PerModel::gather`] found.
pub struct Gathered<T> {
    /// Per item asked for, in order: its figure, once computed (`None`
    /// while queued, or when it has none).
    pub figures: Vec<Option<Rc<T>>>,
    /// Items whose figure is still to be computed.
    pub pending: usize,
}

impl PerModel {
    /// `what` names the pieces in the page's status line.
    pub fn new(what: &'static str) -> Self {
        PerModel {
            kept: StoredValue::new_local(Vec::new()),
            computed: RwSignal::new(0),
            piece: scheduler::key(),
            what,
        }
    }

    /// The figures of `keys`, in order; the first one not kept is computed
    /// by `make` (given its index in `keys`) in a piece of its own. Figures
    /// of keys no longer asked for are dropped. Tracks the figures stored,
    /// so the effect calling it runs again as each arrives.
    pub fn gather<T: 'static>(
        self,
        keys: Vec<u64>,
        make: impl FnOnce(usize) -> Option<T> + 'static,
    ) -> Gathered<T> {
        let (found, missing) = self.find(&keys);
        let pending = found.iter().filter(|f| f.is_none()).count();
        if let Some(i) = missing {
            self.queue(
                keys[i],
                Box::new(move || make(i).map(|t| Rc::new(t) as Rc<dyn Any>)),
            );
        }
        let figures = found
            .into_iter()
            .map(|f| f.flatten().and_then(|a| a.downcast::<T>().ok()))
            .collect();
        Gathered { figures, pending }
    }

    /// Per key its figure (`None`: not kept yet), and the first key not kept.
    fn find(self, keys: &[u64]) -> (Vec<Option<Kept>>, Option<usize>) {
        self.computed.track();
        self.kept
            .update_value(|kept| kept.retain(|(k, _)| keys.contains(k)));
        let found: Vec<Option<Kept>> = self.kept.with_value(|kept| {
            keys.iter()
                .map(|key| kept.iter().find(|(k, _)| k == key).map(|(_, f)| f.clone()))
                .collect()
        });
        let missing = found.iter().position(Option::is_none);
        (found, missing)
    }

    /// Computes `make` in a piece of its own and keeps it under `key`.
    fn queue(self, key: u64, make: Box<dyn FnOnce() -> Kept>) {
        scheduler::push(self.piece, self.what, move || {
            let figure = make();
            // try_: the section may be gone when the piece runs.
            if self
                .kept
                .try_update_value(|kept| kept.push((key, figure)))
                .is_some()
            {
                self.computed.try_update(|n| *n += 1);
            }
        });
    }
}
