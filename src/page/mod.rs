//! What the page keeps and shares, apart from how it is drawn: the URL
//! query of its sections ([`query`]) and the session document it stores
//! and exports ([`session`]). Plain Rust over the engine, compiled on
//! every target so it is unit-tested natively; `ui` (the Leptos view)
//! reads and writes through it. The engine never imports `page`.

pub mod frame;
pub mod query;
pub mod session;
