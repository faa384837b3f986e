//! System identification: least-squares ARX (the reference), NARX MLP and
//! RBF networks and their trainers.

pub mod arx;
