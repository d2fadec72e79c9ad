//! gpr tests.
