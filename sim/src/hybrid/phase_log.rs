//! The phases one step went through, with their end times: a fixed-size record, so a step stays
//! allocation-free.

/// Most phases one step may pass through (more is a phase graph that cycles inside a step).
pub const MAX_PHASE_SPANS: usize = 8;

/// The phases of one step in order, each with the time \[s\] into the step at which it ended.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PhaseLog {
    len: usize,
    phase: [usize; MAX_PHASE_SPANS],
    end: [f64; MAX_PHASE_SPANS],
    /// 1 + the index of the span the heel strike ended (0: none recorded).
    struck: usize,
}

/// One phase of a step: its index in [`crate::model::Walker::phase_names`] and its time span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseSpan {
    /// Index of the phase.
    pub phase: usize,
    /// Time into the step at which it started \[s\].
    pub start: f64,
    /// Time into the step at which it ended \[s\].
    pub end: f64,
}

impl PhaseSpan {
    /// How long the phase lasted \[s\].
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

impl PhaseLog {
    /// Records that `phase` ended at `t` \[s\]; `false` if the log is full.
    pub(crate) fn push(&mut self, phase: usize, t: f64) -> bool {
        if self.len == MAX_PHASE_SPANS {
            return false;
        }
        self.phase[self.len] = phase;
        self.end[self.len] = t;
        self.len += 1;
        true
    }

    /// Marks the last recorded span as the one the heel strike ended.
    pub(crate) fn mark_strike(&mut self) {
        self.struck = self.len;
    }

    /// The phase the heel strike ended, once recorded (a step whose Poincare section is inside
    /// it goes on past the heel strike, so this need not be the last span's).
    pub fn strike_phase(&self) -> Option<usize> {
        self.struck.checked_sub(1).map(|i| self.phase[i])
    }

    /// The time into the step \[s\] of the heel strike, once recorded.
    pub fn strike_time(&self) -> Option<f64> {
        self.struck.checked_sub(1).map(|i| self.end[i])
    }

    /// The spans in order.
    pub fn spans(&self) -> impl Iterator<Item = PhaseSpan> + '_ {
        (0..self.len).map(|i| PhaseSpan {
            phase: self.phase[i],
            start: if i == 0 { 0.0 } else { self.end[i - 1] },
            end: self.end[i],
        })
    }

    /// Number of phases recorded.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}
