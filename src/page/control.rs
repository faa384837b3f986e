//! The Control section's kept settings (kept as `control.*`): the rows of
//! `CONTROL_FIELDS` its fields show (`control::forms::FORM_KEYS`), linked
//! by the key alone as `flexarm control`'s options (`kp=1.5`), and its
//! choices (reference, shaper, end feedback), kept but in no link.

use super::kept::{Kept, Kind, Section, choice, kept, refs, row, same, unlinked};
use crate::engine::control::forms::FORM_KEYS;
use crate::engine::control::{CONTROL_FIELDS, EndFeedback, ReferenceKind, ShaperKind};

pub static SECTION: Section = Section {
    key: "control",
    prefix: "",
};

/// The shaper's frequency: empty (the analytic first mode) unless given.
const OPTIONAL: &str = "shaper-frequency";

/// A number for the row of each of [`FORM_KEYS`], kept and named by its
/// key, in form order.
pub static FIELDS: [Kept; FORM_KEYS.len()] = {
    let mut out = [kept(&SECTION, "", "", Kind::Number(&CONTROL_FIELDS[0])); FORM_KEYS.len()];
    let mut i = 0;
    while i < FORM_KEYS.len() {
        let (key, row) = (FORM_KEYS[i], row(CONTROL_FIELDS, FORM_KEYS[i]));
        let kind = if same(key, OPTIONAL) {
            Kind::Optional(row)
        } else {
            Kind::Number(row)
        };
        out[i] = kept(&SECTION, key, key, kind);
        i += 1;
    }
    out
};

pub static REFERENCE: Kept = unlinked(choice(
    &SECTION,
    "reference",
    "reference",
    &ReferenceKind::CHOICES,
    ReferenceKind::Smooth.key(),
));
pub static SHAPER: Kept = unlinked(choice(
    &SECTION,
    "shaper",
    "shaper",
    &ShaperKind::CHOICES,
    ShaperKind::None.key(),
));
pub static END_FEEDBACK: Kept = unlinked(choice(
    &SECTION,
    "end-feedback",
    "end-feedback",
    &EndFeedback::CHOICES,
    EndFeedback::None.key(),
));

/// The section's number rows, in form order (and a link's).
pub static FIELD_ROWS: [&Kept; FORM_KEYS.len()] = refs(&FIELDS);
/// Its choices.
pub static CHOICE_ROWS: [&Kept; 3] = [&REFERENCE, &SHAPER, &END_FEEDBACK];
