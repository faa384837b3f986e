//! signal integration tests (placeholder: being written)
