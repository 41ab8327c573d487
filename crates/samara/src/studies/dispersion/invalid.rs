//! The [`InvalidValue`] errors of a dispersion: the full key, the value as shown, what is
//! allowed.

use crate::validate::{compact, InvalidValue};

/// An [`InvalidValue`] of `key`: `value` (as shown) is not `allowed`.
pub(super) fn invalid(key: String, value: impl Shown, allowed: impl Into<String>) -> InvalidValue {
    InvalidValue {
        key,
        value: value.shown(),
        allowed: allowed.into(),
    }
}

/// A value as an error message shows it: numbers in [`compact`] form (never 300 digits).
pub(super) trait Shown {
    /// The value as the message shows it.
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        compact(*self)
    }
}

impl Shown for &str {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for String {
    fn shown(&self) -> String {
        self.clone()
    }
}

impl Shown for &String {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for usize {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for i32 {
    fn shown(&self) -> String {
        self.to_string()
    }
}
