//! criterion benchmarks: ga (placeholder)
fn main() {}
