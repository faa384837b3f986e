//! The Leptos page (placeholder)
pub mod worker { pub fn start() {} }
pub fn mount() {}
