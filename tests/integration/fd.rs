//! fd integration tests (placeholder: being written)
