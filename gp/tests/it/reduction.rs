//! reduction tests.
