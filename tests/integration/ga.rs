//! ga integration tests (placeholder: being written)
