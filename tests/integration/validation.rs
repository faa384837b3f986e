//! validation integration tests (placeholder: being written)
