//! Serde helpers: `f64` vectors whose non-finite entries are written as
//! JSON `null` (what `serde_json` does anyway) and read back as `NaN`.

/// `Vec<f64>` with `null` for non-finite entries.
pub mod vec {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes finite values as numbers, others as `null`.
    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let opt: Vec<Option<f64>> = v.iter().map(|&a| a.is_finite().then_some(a)).collect();
        opt.serialize(s)
    }

    /// Reads numbers, and `null` as `NaN`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let opt = Vec::<Option<f64>>::deserialize(d)?;
        Ok(opt.into_iter().map(|a| a.unwrap_or(f64::NAN)).collect())
    }
}

/// `Vec<Vec<f64>>` with `null` for non-finite entries.
pub mod grid {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes finite values as numbers, others as `null`.
    pub fn serialize<S: Serializer>(v: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
        let opt: Vec<Vec<Option<f64>>> = v
            .iter()
            .map(|row| row.iter().map(|&a| a.is_finite().then_some(a)).collect())
            .collect();
        opt.serialize(s)
    }

    /// Reads numbers, and `null` as `NaN`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
        let opt = Vec::<Vec<Option<f64>>>::deserialize(d)?;
        Ok(opt
            .into_iter()
            .map(|row| row.into_iter().map(|a| a.unwrap_or(f64::NAN)).collect())
            .collect())
    }
}
