//! criterion benchmarks: nn (placeholder)
fn main() {}
