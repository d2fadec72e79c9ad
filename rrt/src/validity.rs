//! State validity: the one callback every planner needs.

use crate::batch::{StateBatch, each_valid};
use crate::error::Contact;

/// Says whether a state is valid (collision-free, within whatever the application requires).
///
/// Any `Fn(&[f64]) -> bool` is a checker, so a closure over a robot's collision model is enough.
/// Called through `&self`; no `Send`/`Sync` bound, so a checker may count calls in a `Cell`
/// (wrap a thread-safe one in an `Arc` to share it across planners on several threads).
pub trait ValidityChecker {
    /// Whether `q` is valid. Must be a pure function of `q`.
    fn is_valid(&self, q: &[f64]) -> bool;

    /// What touches what at an invalid `q`, for error messages about start and goal states.
    /// `None`: unknown (the default), or `q` is valid.
    fn contact(&self, _q: &[f64]) -> Option<Contact> {
        None
    }

    /// Whether every state of `batch` is valid; may stop at the first invalid one. The
    /// default asks [`is_valid`](Self::is_valid) state by state ([`each_valid`]); a checker
    /// that tests several states at once (SIMD lanes) overrides it, and must give the answer
    /// `is_valid` would.
    #[inline]
    fn all_valid(&self, batch: &StateBatch) -> bool {
        each_valid(self, batch)
    }
}

impl<F: Fn(&[f64]) -> bool> ValidityChecker for F {
    #[inline]
    fn is_valid(&self, q: &[f64]) -> bool {
        self(q)
    }
}

/// Every state is valid (free space; tests and benches).
#[derive(Debug, Clone, Copy, Default)]
pub struct AlwaysValid;

impl ValidityChecker for AlwaysValid {
    #[inline]
    fn is_valid(&self, _q: &[f64]) -> bool {
        true
    }
}

/// A shared checker (one collision model, several planners or threads).
impl<T: ValidityChecker + ?Sized> ValidityChecker for std::sync::Arc<T> {
    #[inline]
    fn is_valid(&self, q: &[f64]) -> bool {
        (**self).is_valid(q)
    }

    fn contact(&self, q: &[f64]) -> Option<Contact> {
        (**self).contact(q)
    }

    #[inline]
    fn all_valid(&self, batch: &StateBatch) -> bool {
        (**self).all_valid(batch)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cspace::SphereWorld;
    use std::sync::Arc;

    #[test]
    fn closures_and_shared_checkers() {
        let w = Arc::new(
            SphereWorld::new(vec![-1.0; 2], vec![1.0; 2], &[(vec![0.0, 0.0], 0.5)]).unwrap(),
        );
        let shared = Arc::clone(&w);
        assert!(!shared.is_valid(&[0.0, 0.0]));
        assert_eq!(
            shared.contact(&[0.0, 0.0]),
            Some(Contact {
                body: None,
                obstacle: Some(0)
            })
        );
        let borrowed = |q: &[f64]| w.is_valid(q);
        assert!(borrowed.is_valid(&[0.9, 0.9]));
        assert_eq!(borrowed.contact(&[0.0, 0.0]), None);
        assert!(AlwaysValid.is_valid(&[f64::NAN]));
    }
}
