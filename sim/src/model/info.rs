//! Hand-written types the generated modules share.

/// A model parameter as the model file declares it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamInfo {
    pub name: &'static str,
    /// Unit, as written in the model file (`kg`, `N m s/rad`).
    pub unit: &'static str,
    pub doc: &'static str,
    /// Default value in `unit`; NaN for a derived parameter.
    pub default: f64,
    /// Expression of a derived parameter (plain text), empty for a base one.
    pub derived: &'static str,
}

/// Why a parameter could not be set.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SetError {
    /// No parameter of that name.
    Unknown(String),
    /// The parameter is derived from others and cannot be set directly.
    Derived(String),
}

impl std::fmt::Display for SetError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetError::Unknown(n) => write!(f, "unknown parameter `{n}`"),
            SetError::Derived(n) => write!(
                f,
                "`{n}` is derived from other parameters; set those instead"
            ),
        }
    }
}

impl std::error::Error for SetError {}
