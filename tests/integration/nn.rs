//! nn integration tests (placeholder: being written)
