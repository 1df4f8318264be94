//! Limit cycles.
