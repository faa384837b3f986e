//! control integration tests (placeholder: being written)
