//! criterion benchmarks: fd (placeholder)
fn main() {}
