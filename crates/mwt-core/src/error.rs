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
    /// Point `i` is so far from the origin that squared distances could overflow.
    TooLarge {
        i: usize,
        x: f64,
        y: f64,
        limit: f64,
    },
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
                "points {i} and {j} are duplicates at ({x}, {y}); remove them or load with dedupe=True"
            ),
            MwtError::NonFinite { i, x, y } => {
                write!(f, "point {i} has a non-finite coordinate ({x}, {y})")
            }
            MwtError::TooLarge { i, x, y, limit } => write!(
                f,
                "point {i} at ({x}, {y}) exceeds |coordinate| <= {limit:e}; squared distances would overflow (rescale the input)"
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
