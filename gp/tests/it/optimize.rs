//! optimize tests.
