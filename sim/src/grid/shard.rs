//! `--shard I/N`: which share of a grid's work units one process computes.
//!
//! A grid command split over a cluster runs N times, each time with a different I in 0..N; work
//! unit k belongs to shard k % N, so the shares are disjoint, cover the grid, and are known from
//! I and N alone (no coordination between the processes). When `--shard` is not given, a Slurm
//! job array names the share through its environment: SLURM_ARRAY_TASK_ID with
//! SLURM_ARRAY_TASK_COUNT (offset by SLURM_ARRAY_TASK_MIN when that is set), or with
//! SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_MAX; an array with a step (`--array=0-6:2`: IDs 0,
//! 2, 4, 6) divides by SLURM_ARRAY_TASK_STEP, so its tasks are shards 0..3 of 4. An array of
//! listed IDs (`--array=1,3,7`) that are no such progression names no share from its
//! environment: it is an error that asks for `--shard I/N`. The environment comes in as a lookup
//! function, so the parsing is tested without touching the process's variables.

use serde::{Deserialize, Serialize};

/// Share `index` of `count` (0 <= index < count).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which share, from 0.
    pub index: usize,
    /// Number of shares.
    pub count: usize,
}

/// Why a shard specification is rejected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// A shard is not `I/N` with whole numbers.
    #[error("shard `{0}` is not I/N with whole numbers I and N (e.g. 0/4)")]
    Malformed(String),
    /// N is 0 or I is not below N.
    #[error("{what}: shard {index} of {count} does not exist (need 0 <= I < N, N >= 1)")]
    OutOfRange {
        /// Where the numbers came from.
        what: String,
        /// I.
        index: i64,
        /// N.
        count: i64,
    },
    /// A Slurm variable that is not a whole number.
    #[error("environment variable {name}=`{value}` is not a whole number")]
    BadVariable {
        /// The variable.
        name: String,
        /// Its value.
        value: String,
    },
    /// SLURM_ARRAY_TASK_ID without the variables that give the number of tasks.
    #[error("SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_MAX are: the number of shards is unknown (name the shard as I/N)")]
    NoCount,
    /// An array whose task IDs are not MIN, MIN + STEP, ..., MAX (a list of IDs, or an ID off the
    /// step): its environment does not say which share a task is.
    #[error("the Slurm array's task IDs are not MIN, MIN + STEP, ..., MAX (SLURM_ARRAY_TASK_ID {id}, MIN {min}, MAX {max}, STEP {step}, COUNT {count}): an array of listed IDs such as --array=1,3,7 names no share; give --shard I/N in the job script")]
    Irregular {
        /// SLURM_ARRAY_TASK_ID.
        id: i64,
        /// SLURM_ARRAY_TASK_MIN (0 when not set).
        min: i64,
        /// SLURM_ARRAY_TASK_MAX (or `?`: not set), as text.
        max: String,
        /// SLURM_ARRAY_TASK_STEP (1 when not set).
        step: i64,
        /// SLURM_ARRAY_TASK_COUNT (or `?`), as text.
        count: String,
    },
}

impl Shard {
    /// Every unit in one share: the unsharded run.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// A checked shard.
    pub fn new(index: i64, count: i64, what: &str) -> Result<Self, ShardError> {
        if count < 1 || index < 0 || index >= count {
            return Err(ShardError::OutOfRange {
                what: what.to_string(),
                index,
                count,
            });
        }
        Ok(Self {
            index: index as usize,
            count: count as usize,
        })
    }

    /// `I/N` (as the command line's `--shard` takes it).
    pub fn parse(s: &str) -> Result<Self, ShardError> {
        let bad = || ShardError::Malformed(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let num = |t: &str| t.trim().parse::<i64>().map_err(|_| bad());
        Self::new(num(i)?, num(n)?, &format!("shard {s}"))
    }

    /// The share a Slurm job array's environment names, or `None` outside an array job.
    pub fn from_env(lookup: impl Fn(&str) -> Option<String>) -> Result<Option<Self>, ShardError> {
        let var = |name: &str| -> Result<Option<i64>, ShardError> {
            match lookup(name) {
                None => Ok(None),
                Some(v) if v.trim().is_empty() => Ok(None),
                Some(v) => v
                    .trim()
                    .parse::<i64>()
                    .map(Some)
                    .map_err(|_| ShardError::BadVariable {
                        name: name.to_string(),
                        value: v,
                    }),
            }
        };
        let Some(id) = var("SLURM_ARRAY_TASK_ID")? else {
            return Ok(None);
        };
        let (min, max) = (var("SLURM_ARRAY_TASK_MIN")?, var("SLURM_ARRAY_TASK_MAX")?);
        let given_count = var("SLURM_ARRAY_TASK_COUNT")?;
        let step = var("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1);
        let what = "the Slurm array environment";
        // The task IDs are min, min + step, ..., max: their number, where min and max say it.
        let span = match (min, max) {
            (Some(lo), Some(hi)) if step >= 1 && hi >= lo => Some((hi - lo) / step + 1),
            _ => None,
        };
        let count = match (given_count, span) {
            (Some(c), _) => c,
            (None, Some(s)) => s,
            (None, None) if min.is_some() && max.is_some() => 0,
            (None, None) => return Err(ShardError::NoCount),
        };
        let offset = id - min.unwrap_or(0);
        let regular = step >= 1
            && offset % step == 0
            && span.is_none_or(|s| s == count)
            && min.zip(max).is_none_or(|(lo, hi)| (hi - lo) % step == 0);
        if !regular && offset >= 0 {
            let text = |v: Option<i64>| v.map_or("?".to_string(), |v| v.to_string());
            return Err(ShardError::Irregular {
                id,
                min: min.unwrap_or(0),
                max: text(max),
                step,
                count: text(given_count),
            });
        }
        Self::new(offset.div_euclid(step.max(1)), count, what).map(Some)
    }

    /// `--shard` if given, else the Slurm environment's share, else `None` (the whole grid).
    pub fn resolve(
        flag: Option<&str>,
        lookup: impl Fn(&str) -> Option<String>,
    ) -> Result<Option<Self>, ShardError> {
        match flag {
            Some(s) => Self::parse(s).map(Some),
            None => Self::from_env(lookup),
        }
    }

    /// Whether work unit `unit` is this shard's.
    pub fn owns(&self, unit: usize) -> bool {
        unit % self.count == self.index
    }

    /// The units of `0..units` this shard owns.
    pub fn units(&self, units: usize) -> Vec<usize> {
        (0..units).filter(|u| self.owns(*u)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |n| {
            vars.iter()
                .find(|(k, _)| *k == n)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn flag() {
        assert_eq!(Shard::parse("1/3"), Ok(Shard { index: 1, count: 3 }));
        assert_eq!(Shard::parse(" 0 / 1 "), Ok(Shard::WHOLE));
        for bad in ["1", "a/2", "1/", "/2", "1/2/3", "1.5/2"] {
            assert_eq!(Shard::parse(bad), Err(ShardError::Malformed(bad.into())));
        }
        for bad in ["3/3", "0/0", "-1/2", "4/2"] {
            assert!(matches!(
                Shard::parse(bad),
                Err(ShardError::OutOfRange { .. })
            ));
        }
    }

    #[test]
    fn slurm_environment() {
        assert_eq!(Shard::from_env(env(&[])), Ok(None));
        let with_count = [
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(
            Shard::from_env(env(&with_count)),
            Ok(Some(Shard { index: 2, count: 4 }))
        );
        // An array 1-4: IDs 1..=4 are shards 0..=3.
        let offset = [
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ];
        assert_eq!(
            Shard::from_env(env(&offset)),
            Ok(Some(Shard { index: 3, count: 4 }))
        );
        let min_max = [
            ("SLURM_ARRAY_TASK_ID", "11"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_MAX", "12"),
        ];
        assert_eq!(
            Shard::from_env(env(&min_max)),
            Ok(Some(Shard { index: 1, count: 3 }))
        );
        assert_eq!(
            Shard::from_env(env(&[("SLURM_ARRAY_TASK_ID", "1")])),
            Err(ShardError::NoCount)
        );
        assert!(matches!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "x"),
                ("SLURM_ARRAY_TASK_COUNT", "2")
            ])),
            Err(ShardError::BadVariable { .. })
        ));
        assert!(matches!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_COUNT", "2")
            ])),
            Err(ShardError::OutOfRange { .. })
        ));
        // An array with a step, --array=0-6:2: IDs 0, 2, 4, 6 are shards 0..=3 of 4, with or
        // without the count.
        for id in [0, 2, 4, 6] {
            let id = id.to_string();
            let stepped = [
                ("SLURM_ARRAY_TASK_ID", id.as_str()),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "6"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
            ];
            let want = Ok(Some(Shard {
                index: id.parse::<usize>().unwrap() / 2,
                count: 4,
            }));
            assert_eq!(Shard::from_env(env(&stepped)), want);
            assert_eq!(
                Shard::from_env(env(&stepped[..1]
                    .iter()
                    .chain(&stepped[2..])
                    .copied()
                    .collect::<Vec<_>>())),
                want
            );
        }
        // A list of IDs, --array=1,3,7 (three tasks between 1 and 7), and an ID off the step:
        // no share can be told.
        for (id, step) in [("3", "1"), ("3", "2"), ("5", "3")] {
            let listed = [
                ("SLURM_ARRAY_TASK_ID", id),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_MAX", "7"),
                ("SLURM_ARRAY_TASK_STEP", step),
            ];
            assert!(
                matches!(
                    Shard::from_env(env(&listed)),
                    Err(ShardError::Irregular { .. })
                ),
                "{listed:?}"
            );
        }
        // --shard wins over the environment.
        assert_eq!(
            Shard::resolve(Some("0/2"), env(&with_count)),
            Ok(Some(Shard { index: 0, count: 2 }))
        );
    }

    #[test]
    fn shares_are_disjoint_and_cover() {
        let n = 3;
        let mut seen = [0; 10];
        for i in 0..n {
            for u in (Shard { index: i, count: n }).units(10) {
                seen[u] += 1;
            }
        }
        assert!(seen.iter().all(|c| *c == 1));
        assert_eq!(Shard::WHOLE.units(4), vec![0, 1, 2, 3]);
    }
}
