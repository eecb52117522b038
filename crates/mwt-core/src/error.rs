//! Errors of the core. Every variant says what is wrong and where (point or
//! edge indices), so the Python layer can turn it into a clear message.

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum MwtError {
    /// Fewer than 3 points.
    TooFewPoints { n: usize },
    /// All points lie on one line: there is no triangle.
    AllCollinear { n: usize },
    /// Points `i` and `j` have identical coordinates.
    DuplicatePoint { i: usize, j: usize, x: f64, y: f64 },
    /// Point `i` has a NaN or infinite coordinate.
    NonFinite { i: usize, x: f64, y: f64 },
    /// Point `i` has a coordinate beyond [`crate::geometry::points::COORD_MAX`] in absolute value.
    TooLarge { i: usize, x: f64, y: f64 },
    /// Point `i` has a nonzero coordinate below [`crate::geometry::points::COORD_MIN`] in absolute value.
    TooSmall { i: usize, x: f64, y: f64 },
    /// Edge `k` references a point index outside 0..n.
    EdgeOutOfRange { k: usize, a: i64, b: i64, n: usize },
    /// An edge joins a point to itself.
    DegenerateEdge { k: usize, a: usize },
    /// A parameter is out of its range or unknown.
    Parameter { name: String, message: String },
    /// Anything else that makes the input unusable.
    Invalid(String),
}

pub type MwtResult<T> = Result<T, MwtError>;

/// A number for a message: as written for everyday magnitudes, in scientific
/// notation beyond them (`1e300`, not 301 digits; `1e-170`, not 170 zeros).
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl fmt::Display for MwtError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MwtError::TooFewPoints { n } => {
                write!(f, "a triangulation needs at least 3 points, got {n}")
            }
            MwtError::AllCollinear { n } => write!(
                f,
                "all {n} points are collinear: they span no triangle (add a point off the line)"
            ),
            MwtError::DuplicatePoint { i, j, x, y } => write!(
                f,
                "points {i} and {j} are duplicates at ({}, {}); remove them or load with dedupe=True",
                num(*x),
                num(*y)
            ),
            MwtError::NonFinite { i, x, y } => {
                write!(
                    f,
                    "point {i} has a non-finite coordinate ({}, {})",
                    num(*x),
                    num(*y)
                )
            }
            MwtError::TooLarge { i, x, y } => write!(
                f,
                "point {i} at ({}, {}) is out of range: |coordinate| must be at most 2^201 \
                 (about 3.2e60), the largest the exact predicates handle; rescale the input",
                num(*x),
                num(*y)
            ),
            MwtError::TooSmall { i, x, y } => write!(
                f,
                "point {i} at ({}, {}) is out of range: a nonzero |coordinate| must be at least \
                 2^-142 (about 1.8e-43), the smallest the exact predicates handle; round it to 0 \
                 or rescale the input",
                num(*x),
                num(*y)
            ),
            MwtError::EdgeOutOfRange { k, a, b, n } => write!(
                f,
                "edge {k} = ({a}, {b}) references a point outside 0..{n}"
            ),
            MwtError::DegenerateEdge { k, a } => {
                write!(f, "edge {k} joins point {a} to itself")
            }
            MwtError::Parameter { name, message } => write!(f, "parameter '{name}': {message}"),
            MwtError::Invalid(msg) => write!(f, "{msg}"),
        }
    }
}

impl std::error::Error for MwtError {}

impl MwtError {
    pub fn param(name: &str, message: impl Into<String>) -> Self {
        MwtError::Parameter {
            name: name.to_string(),
            message: message.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_numbers_are_printed_in_scientific_notation() {
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(-1234.25), "-1234.25");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1e300), "1e300");
        assert_eq!(num(-1.5e-170), "-1.5e-170");
        let e = MwtError::TooLarge {
            i: 1,
            x: 1e300,
            y: 0.0,
        };
        let text = e.to_string();
        assert!(text.contains("(1e300, 0)") && text.len() < 200, "{text}");
    }
}
